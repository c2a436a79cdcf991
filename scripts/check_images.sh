#!/usr/bin/env bash
# Builds and checks every sam container image with podman, from a clean clone of the current commit.
# Manual, not part of CI (needs podman, root, ~8 GB of disk and ~15-20 minutes on 2 cores). Run it whenever
# docker/, scripts/setup.sh or the shipped targets change, and record its summary in docker/README.md.
#   bash scripts/check_images.sh [WORKDIR]          (as root, from anywhere in the repository)
# It checks:
#   1. the three images build from a clean clone (docker/Dockerfile --target server / learner / bridge; one
#      shared, cached build stage), and every binary in them finds its libraries (ldd, inside the build);
#   2. the server image on loopback with override flags (--host 127.0.0.1 --port N), and the SAM_PORT default;
#   3. health answers SERVING, a random episode from the Python client outside the container (on this
#      machine when it has the build set, and from the learner image), SIGTERM exits 0;
#   4. a short training run in the learner image, in-process (no network) and against the server container;
#   5. the bridge image serves its fake world (--fake-world) on loopback: health SERVING, a random episode;
#   6. the compose files parse and resolve (podman-compose --dry-run, plus a structural check);
#   7. the image sizes.
# Where no registry can be reached, the debian:12 base image is made locally with debootstrap (minbase, apt
# caches and lists removed like the official image), from the archive apt uses here.
set -euo pipefail
repo=$(git -C "$(dirname "$0")" rev-parse --show-toplevel)
W=${1:-/var/tmp/sam-check-images}
[ "$(id -u)" -eq 0 ] || { echo "check_images: run as root" >&2; exit 2; }
# shellcheck source-path=SCRIPTDIR source=containers/podman_images.sh
source "$repo/scripts/containers/podman_images.sh"

step "tools"
podman_prepare "$W"
step "base image"
podman_base_image "$W"
step "clean clone"
podman_build_images "$repo" "$W" check

cleanup() {
  podman rm -f sam-check-server sam-check-env sam-check-bridge >/dev/null 2>&1 || true
  podman network rm -f samcheck_default >/dev/null 2>&1 || true
}
trap cleanup EXIT
cleanup

step "server image on loopback with override flags"
port=$((20000 + RANDOM % 20000))
podman run -d --name sam-check-server --network host sam-server:check \
  --host 127.0.0.1 --port "$port" --stats-interval 0 >/dev/null
for _ in $(seq 60); do podman logs sam-check-server 2>/dev/null | grep -q "ready on" && break; sleep 1; done
podman logs sam-check-server 2>&1 | grep "ready on 127.0.0.1:$port"

step "health and a random episode from the Python client outside the container"
if /usr/bin/python3 -c 'import grpc, numpy' 2>/dev/null && command -v protoc >/dev/null \
   && command -v grpc_python_plugin >/dev/null; then
  bash scripts/python/generate_stubs.sh "$W/stubs" >/dev/null
  /usr/bin/python3 scripts/containers/grpc_probe.py "127.0.0.1:$port"
  timed "random episode, client on this machine" env SAM_PYTHON_STUBS="$W/stubs" \
    /usr/bin/python3 scripts/python/random_episode.py --address "127.0.0.1:$port" --max-steps 50
else
  echo "this machine has no python3-grpcio/numpy/protoc (scripts/setup.sh): client only from the learner image"
  podman run --rm --network host -v "$PWD/scripts/containers:/probe:ro" --entrypoint /usr/bin/python3 \
    sam-learner:check /probe/grpc_probe.py "127.0.0.1:$port"
fi
timed "random episode, client in the learner image" \
  podman run --rm --network host --entrypoint /usr/bin/python3 sam-learner:check \
  /opt/sam/scripts/python/random_episode.py --address "127.0.0.1:$port" --max-steps 50

step "short training runs in the learner image"
timed "training in-process, --network none" \
  podman run --rm --network none sam-learner:check --env SmallEmpty --set network=small \
  --set total_timesteps=50 --set learning_starts=20 --set batch_size=4 --out /tmp/r --no-progress
timed "training against the server container" \
  podman run --rm --network host sam-learner:check --env SmallEmpty --set network=small \
  --servers "127.0.0.1:$port" --envs-per-server 2 \
  --set total_timesteps=50 --set learning_starts=20 --set batch_size=4 --out /tmp/r --no-progress

step "SIGTERM stops the server cleanly"
podman stop -t 30 sam-check-server >/dev/null
code=$(podman inspect sam-check-server --format '{{.State.ExitCode}}')
podman logs sam-check-server 2>&1 | tail -1
[ "$code" = 0 ] || { echo "check_images: the server exited $code after SIGTERM" >&2; exit 1; }
echo "exit code 0"

step "the image's defaults: SAM_HOST=0.0.0.0, SAM_PORT from -e"
port2=$((port + 1))
podman run -d --name sam-check-env --network host -e SAM_PORT="$port2" sam-server:check --stats-interval 0 >/dev/null
for _ in $(seq 60); do podman logs sam-check-env 2>/dev/null | grep -q "ready on" && break; sleep 1; done
podman logs sam-check-env 2>&1 | grep "ready on 0.0.0.0:$port2"
podman stop -t 30 sam-check-env >/dev/null

step "the bridge image serves its fake world"
bridge_port=$((port + 2))
podman run -d --name sam-check-bridge --network host sam-bridge:check --fake-world --host 127.0.0.1 \
  --port "$bridge_port" >/dev/null
for _ in $(seq 60); do podman logs sam-check-bridge 2>/dev/null | grep -q "ready on" && break; sleep 1; done
podman logs sam-check-bridge 2>&1 | grep "ready on 127.0.0.1:$bridge_port"
podman run --rm --network host -v "$PWD/scripts/containers:/probe:ro" --entrypoint /usr/bin/python3 \
  sam-learner:check /probe/grpc_probe.py "127.0.0.1:$bridge_port"
timed "random episode against the bridge's fake world" \
  podman run --rm --network host --entrypoint /usr/bin/python3 sam-learner:check \
  /opt/sam/scripts/python/random_episode.py --address "127.0.0.1:$bridge_port" --max-steps 5
podman stop -t 30 sam-check-bridge >/dev/null
echo "bridge exit code $(podman inspect sam-check-bridge --format '{{.State.ExitCode}}')"

step "compose files"
/usr/bin/python3 - docker/compose.yaml docker/compose.pinned.yaml <<'EOF'
import sys, yaml
base, pinned = (yaml.safe_load(open(path)) for path in sys.argv[1:3])
services = base["services"]
servers = [name for name, s in services.items() if s["image"].startswith("sam-server")]
learner = services["learner"]
assert servers and learner["image"].startswith("sam-learner"), services
for name, s in services.items():
    assert "cpuset" not in s, f"{name}: compose.yaml must not pin CPUs (compose.pinned.yaml opts in)"
    assert s["build"]["target"] in ("server", "learner") and s["build"]["dockerfile"] == "docker/Dockerfile"
listed = learner["command"][learner["command"].index("--servers") + 1].split(",")
assert sorted(a.split(":")[0] for a in listed) == sorted(servers), (listed, servers)
assert set(learner["depends_on"]) == set(servers)
assert set(pinned["services"]) <= set(services) and all("command" not in s for s in pinned["services"].values())
print(f"compose.yaml: servers {', '.join(servers)} (unpinned), learner --servers {','.join(listed)}; "
      f"compose.pinned.yaml pins {', '.join(pinned['services'])}")
EOF
podman-compose version 2>/dev/null | tail -1
for files in "-f docker/compose.yaml" "-f docker/compose.yaml -f docker/compose.pinned.yaml"; do
  # --dry-run prints the podman commands (it does create the project network, removed by cleanup).
  # shellcheck disable=SC2086
  out=$(SAM_SERVER_THREADS=2 podman-compose --dry-run -p samcheck $files up -d --no-build 2>&1)
  runs=$(grep -c '^podman run' <<<"$out" || true)
  echo "podman-compose $files: $runs containers resolved"
  [ "$runs" = 4 ] || { echo "$out" | tail -20; exit 1; }
done

step "image sizes"
podman images --format '{{.Repository}}:{{.Tag}} {{.Size}}' | grep -E 'sam-(server|learner|bridge):check|debian'
for image in sam-server:check sam-learner:check sam-bridge:check; do
  podman image inspect "$image" --format "$image {{.Size}} bytes"
done
print_times
echo "check_images: all checks passed"
