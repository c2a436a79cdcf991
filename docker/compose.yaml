# Three env servers and one learner on one Docker (or Podman) host.
#   docker compose -f docker/compose.yaml up --build
#   podman-compose -f docker/compose.yaml up --build
# Nothing is pinned, so it starts on any machine: each server steps its instances on
# SAM_SERVER_THREADS workers (default 0 = one per core of the host) and the kernel shares the cores among
# them. To give each server cores of its own (needs 6 CPUs; change the sets in the file for other shapes):
#   docker compose -f docker/compose.yaml -f docker/compose.pinned.yaml up --build
# The learner reaches the servers by service name on the compose network (private, so no token; see
# docker/README.md to add one).
x-env-server: &env-server
  image: sam-server:latest
  build:
    context: ..
    dockerfile: docker/Dockerfile
    target: server
  restart: unless-stopped
  stop_signal: SIGTERM      # finish in-flight steps, close instances, exit 0
  stop_grace_period: 30s
  # The image sets SAM_HOST=0.0.0.0 and SAM_PORT=50051; flags in `command` replace them.
  command: ["--env", "LargeColumns", "--threads", "${SAM_SERVER_THREADS:-0}", "--max-envs", "16",
            "--idle-timeout", "1800"]
  healthcheck:
    test: ["CMD-SHELL", "bash -c '</dev/tcp/127.0.0.1/50051'"]
    interval: 5s
    timeout: 3s
    retries: 5

services:
  env-a:
    <<: *env-server
  env-b:
    <<: *env-server
  env-c:
    <<: *env-server

  learner:
    image: sam-learner:latest
    build:
      context: ..
      dockerfile: docker/Dockerfile
      target: learner
    depends_on:
      env-a: {condition: service_healthy}
      env-b: {condition: service_healthy}
      env-c: {condition: service_healthy}
    command: ["--env", "LargeColumns", "--servers", "env-a:50051,env-b:50051,env-c:50051",
              "--envs-per-server", "2", "--out", "/runs/large-columns"]
    volumes:
      - ./runs:/runs
    restart: "no"
