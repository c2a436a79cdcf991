#!/usr/bin/env bash
# Builds and checks every sam container image with podman, from a clean clone of the current commit.
# Manual, not part of CI (needs podman, root, ~8 GB of disk and ~15-20 minutes on 2 cores). Run it whenever
# docker/, scripts/setup.sh or the shipped targets change, and record its summary in docker/README.md.
#   bash scripts/check_images.sh [WORKDIR]          (as root, from anywhere in the repository)
# It checks:
#   1. both images build from a clean clone (docker/Dockerfile --target server / --target learner; one shared,
#      cached build stage), and every binary in them finds its libraries (ldd, inside the build);
#   2. the server image on loopback with override flags (--host 127.0.0.1 --port N), and the SAM_PORT default;
#   3. health answers SERVING, a random episode from the Python client outside the container (on this
#      machine when it has the build set, and from the learner image), SIGTERM exits 0;
#   4. a short training run in the learner image, in-process (no network) and against the server container;
#   5. the compose files parse and resolve (podman-compose --dry-run, plus a structural check);
#   6. the image sizes.
# Where no registry can be reached, the debian:12 base image is made locally with debootstrap (minbase, apt
# caches and lists removed like the official image), from the archive apt uses here.
set -euo pipefail
repo=$(git -C "$(dirname "$0")" rev-parse --show-toplevel)
W=${1:-/var/tmp/sam-check-images}
[ "$(id -u)" -eq 0 ] || { echo "check_images: run as root" >&2; exit 2; }
start_all=$(date +%s)
step() { echo; echo "== $* ($(($(date +%s) - start_all)) s)"; }
timed() {  # timed NAME COMMAND...: runs it, records "NAME: S s"
  local name=$1 t0; shift; t0=$(date +%s)
  "$@"
  times+=("$name: $(($(date +%s) - t0)) s")
}
times=()

step "tools"
need=()
for tool in podman runc debootstrap podman-compose; do command -v "$tool" >/dev/null || need+=("$tool"); done
if [ ${#need[@]} -gt 0 ]; then
  apt-get -o DPkg::Lock::Timeout=900 update -qq
  DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=900 install -y -qq "${need[@]}" >/dev/null
fi
podman --version
mkdir -p "$W"
# This sandbox needs runc (crun rejects its hybrid cgroups) and ulimits no higher than the VM allows.
printf '[containers]\ndefault_ulimits = ["nofile=20000:20000", "nproc=32768:32768"]\n[engine]\nruntime = "runc"\n' \
  >"$W/containers.conf"
export CONTAINERS_CONF=$W/containers.conf

step "base image"
if ! podman image exists docker.io/library/debian:12 && ! podman pull -q docker.io/library/debian:12 2>/dev/null; then
  mirror=$(awk '/^URIs:/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources)
  rm -rf "$W/rootfs"
  debootstrap --variant=minbase bookworm "$W/rootfs" "$mirror" >"$W/debootstrap.log"
  cp /etc/apt/sources.list.d/debian.sources "$W/rootfs/etc/apt/sources.list.d/"
  rm -f "$W/rootfs/etc/apt/sources.list"
  rm -rf "$W/rootfs/var/cache/apt/archives/"*.deb "$W/rootfs/var/cache/apt/"*.bin "$W/rootfs/var/lib/apt/lists/"*
  printf '127.0.0.1\tlocalhost\n::1\tlocalhost ip6-localhost ip6-loopback\n' >"$W/rootfs/etc/hosts"
  tar -C "$W/rootfs" -c . | podman import - docker.io/library/debian:12 >/dev/null
  rm -rf "$W/rootfs"
fi
podman images docker.io/library/debian:12

step "clean clone of $(git -C "$repo" rev-parse --short HEAD)"
if [ -n "$(git -C "$repo" status --porcelain --untracked-files=no)" ]; then
  echo "check_images: note: uncommitted changes in $repo are not in the clone (it checks HEAD)"
fi
rm -rf "$W/src" && git clone -q "$repo" "$W/src" && cd "$W/src"
git log -1 --format='%h %s' | cut -c1-100

step "build the server image"
timed "build server image (compiles the build stage)" \
  podman build --pull=never --network host -f docker/Dockerfile --target server -t sam-server:check .
step "build the learner image"
timed "build learner image (reuses the build stage)" \
  podman build --pull=never --network host -f docker/Dockerfile --target learner -t sam-learner:check .

cleanup() {
  podman rm -f sam-check-server sam-check-env >/dev/null 2>&1 || true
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
health='import grpc, sys
channel = grpc.insecure_channel(sys.argv[1])
check = channel.unary_unary("/grpc.health.v1.Health/Check")
reply = check(b"", timeout=10)  # empty HealthCheckRequest; the reply is status = 1 (SERVING): 08 01
print("health:", "SERVING" if reply == b"\x08\x01" else reply.hex()); sys.exit(reply != b"\x08\x01")'
if /usr/bin/python3 -c 'import grpc, numpy' 2>/dev/null && command -v protoc >/dev/null \
   && command -v grpc_python_plugin >/dev/null; then
  bash scripts/python/generate_stubs.sh "$W/stubs" >/dev/null
  /usr/bin/python3 -c "$health" "127.0.0.1:$port"
  timed "random episode, client on this machine" env SAM_PYTHON_STUBS="$W/stubs" \
    /usr/bin/python3 scripts/python/random_episode.py --address "127.0.0.1:$port" --max-steps 50
else
  echo "this machine has no python3-grpcio/numpy/protoc (scripts/setup.sh): client only from the learner image"
  podman run --rm --network host --entrypoint /usr/bin/python3 sam-learner:check -c "$health" "127.0.0.1:$port"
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
podman images --format '{{.Repository}}:{{.Tag}} {{.Size}}' | grep -E 'sam-(server|learner):check|debian'
for image in sam-server:check sam-learner:check; do
  podman image inspect "$image" --format "$image {{.Size}} bytes"
done
echo
echo "== times"
printf '  %s\n' "${times[@]}"
echo "  all: $(($(date +%s) - start_all)) s"
echo "check_images: all checks passed"
