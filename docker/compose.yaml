# Three env servers and one learner on one Docker host.
#   docker compose -f docker/compose.yaml up --build
# Each server gets its own CPUs and hosts the learner's instances; the learner reaches them by
# service name on the compose network (private, so no token; see docker/README.md to add one).
x-env-server: &env-server
  image: sam:latest
  build:
    context: ..
    dockerfile: docker/Dockerfile
  restart: unless-stopped
  stop_signal: SIGTERM      # finish in-flight steps, close instances, exit 0
  stop_grace_period: 30s
  healthcheck:
    test: ["CMD-SHELL", "bash -c '</dev/tcp/127.0.0.1/50051'"]
    interval: 5s
    timeout: 3s
    retries: 5

services:
  env-a:
    <<: *env-server
    command: ["--env", "LargeColumns", "--threads", "2", "--max-envs", "16", "--idle-timeout", "1800"]
    cpuset: "0-1"
  env-b:
    <<: *env-server
    command: ["--env", "LargeColumns", "--threads", "2", "--max-envs", "16", "--idle-timeout", "1800"]
    cpuset: "2-3"
  env-c:
    <<: *env-server
    command: ["--env", "LargeColumns", "--threads", "2", "--max-envs", "16", "--idle-timeout", "1800"]
    cpuset: "4-5"

  learner:
    image: sam:latest
    depends_on:
      env-a: {condition: service_healthy}
      env-b: {condition: service_healthy}
      env-c: {condition: service_healthy}
    entrypoint: ["sam_learner"]
    command: ["--env", "LargeColumns", "--servers", "env-a:50051,env-b:50051,env-c:50051",
              "--envs-per-server", "2", "--out", "/runs/large-columns"]
    volumes:
      - ./runs:/runs
    restart: "no"
