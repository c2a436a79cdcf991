# Opt-in CPU pinning for docker/compose.yaml: each env server on two cores of its own (needs CPUs 0-5).
#   SAM_SERVER_THREADS=2 docker compose -f docker/compose.yaml -f docker/compose.pinned.yaml up --build
# SAM_SERVER_THREADS=2 matches each server's workers to the two cores it owns (the server flags stay in
# compose.yaml: podman-compose 1.0.3 appends an override's `command` instead of replacing it). On a host
# with fewer CPUs a server whose set does not exist fails with "requested CPUs are not available": use
# compose.yaml alone there, or edit the sets.
services:
  env-a:
    cpuset: "0-1"
  env-b:
    cpuset: "2-3"
  env-c:
    cpuset: "4-5"
