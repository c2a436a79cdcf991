#!/usr/bin/env bash
# Runs docker/k8s/ and docker/compose.yaml for real on this machine with podman: env servers, a learner
# that trains against them, a server taken away mid-run. Manual, not part of CI (needs podman, root, and
# the images: ~20 minutes on 2 cores to build, seconds to reuse). Record its summary in docker/README.md.
#   bash scripts/check_kube.sh [--rebuild] [WORKDIR]      (as root, from anywhere in the repository)
# Images: sam-server:check and sam-learner:check, the tags scripts/check_images.sh builds, are reused when
# present (their commit is printed); --rebuild, or their absence, builds them from a clean clone of HEAD.
# Kubernetes (`podman kube play`, which runs Deployments and Pods on one node; what it cannot play is
# rewritten by scripts/containers/kube_for_podman.py, each change printed):
#   1. the token in a Secret-like directory (mode 0400), the Deployment sam-env with 2 replicas on a
#      podman network where the headless Service sam-env is a DNS alias of both pods;
#   2. each pod's gRPC health SERVING (the readiness probe's check) and its token enforced;
#   3. the learner Job (its init container resolves sam-env to both pods) for 300 transitions;
#   4. mid-run, one server pod deleted (SIGTERM, as Kubernetes does); the learner must finish its whole
#      budget, with the episodes cut short counted as lost and every transition kept;
#   5. both servers served steps (their shutdown lines), outputs on the sam-runs volume, teardown.
# Compose (`podman-compose up`): the same with docker/compose.yaml cut to 2 servers and the same budget.
set -euo pipefail
repo=$(git -C "$(dirname "$0")" rev-parse --show-toplevel)
rebuild=0
[ "${1:-}" = --rebuild ] && { rebuild=1; shift; }
case "${1:-}" in
  -*) echo "check_kube: unknown option '$1'; usage: check_kube.sh [--rebuild] [WORKDIR]" >&2; exit 2 ;;
esac
[ $# -le 1 ] || { echo "check_kube: one WORKDIR at most; got $*" >&2; exit 2; }
W=${1:-/var/tmp/sam-check-kube}
[ "$(id -u)" -eq 0 ] || { echo "check_kube: run as root" >&2; exit 2; }
# shellcheck source-path=SCRIPTDIR source=containers/podman_images.sh
source "$repo/scripts/containers/podman_images.sh"
tag=check
budget=(--set network=small --set learning_starts=100 --set total_timesteps=200)  # 300 transitions in all
budget_total=300
mid_run_timestep=150

fail() { echo "check_kube: $*" >&2; exit 1; }
# wait_for SECONDS DESCRIPTION COMMAND...: polls COMMAND once a second until it succeeds.
wait_for() {
  local seconds=$1 what=$2; shift 2
  for _ in $(seq "$seconds"); do "$@" && return 0; sleep 1; done
  fail "$what: not within $seconds s"
}
container_state() { podman inspect "$1" --format '{{.State.Status}}' 2>/dev/null || echo missing; }
exited() { [ "$(container_state "$1")" = exited ]; }
# last_timestep CSV: the learner's last logged timestep (steps.csv has a row every 100).
last_timestep() { [ -f "$1" ] && tail -n +2 "$1" | tail -1 | cut -d, -f1 | grep -E '^[0-9]+$' || echo 0; }
reached() { [ "$(last_timestep "$1")" -ge "$2" ] || exited "$3"; }
# rate_after_loss CSV LOST_AT: the learner's transitions per second in the rows after the loss (steps.csv's
# steps_per_s, over each 100) against the row before it; a lost server must not stall the others.
rate_after_loss() {
  /usr/bin/python3 - "$1" "$2" <<'EOF' || fail "the learner slowed down too much after the server was lost"
import csv, sys
rows = [(int(r["timestep"]), float(r["steps_per_s"])) for r in csv.DictReader(open(sys.argv[1]))]
lost_at = int(sys.argv[2])
before = [rate for t, rate in rows if t <= lost_at][-1]
after = [rate for t, rate in rows if t > lost_at]
print(f"  transitions per second: {before:.2f} up to timestep {lost_at}, then {', '.join(f'{r:.2f}' for r in after)}")
assert after and min(after) >= before / 3, "a lost server held the other slots back"
EOF
}
# served_steps CONTAINER: the step count of the server's shutdown line ("shut down after N steps").
served_steps() { podman logs "$1" 2>&1 | sed -n 's/.*shut down after \([0-9]*\) steps.*/\1/p' | tail -1; }
stop_server() {  # stop_server CONTAINER_OR_POD KIND: SIGTERM with a 30 s grace, then its steps and exit code
  local name=$1 kind=$2 container=$3 steps code
  podman "$kind" stop -t 30 "$name" >/dev/null
  steps=$(served_steps "$container"); code=$(podman inspect "$container" --format '{{.State.ExitCode}}')
  echo "$container: exit code $code, served ${steps:-no} steps"
  if [ "$code" != 0 ] || [ "${steps:-0}" -le 0 ]; then fail "$container must exit 0 after serving steps"; fi
}
# check_learner CONTAINER RUN_DIR: exit 0, the whole budget in its summary, its outputs present.
check_learner() {
  local container=$1 run_dir=$2 code summary
  code=$(podman inspect "$container" --format '{{.State.ExitCode}}')
  summary=$(podman logs "$container" 2>/dev/null | grep '^{"transitions"' | tail -1 || true)
  echo "$container: exit code $code"
  echo "  $summary"
  echo "  $(podman logs "$container" 2>&1 | grep -c 'episode lost') episodes cut short by the lost server"
  [ "$code" = 0 ] || { podman logs --tail 30 "$container"; fail "the learner exited $code"; }
  /usr/bin/python3 - "$summary" "$budget_total" <<'EOF' || fail "the learner's summary does not show its whole budget"
import json, sys
summary, budget = json.loads(sys.argv[1]), int(sys.argv[2])
assert summary["total_transitions"] == budget and summary["transitions"] == budget, summary
assert not summary["interrupted"], summary
EOF
  for file in policy.pt config.yml steps.csv episodes.csv success; do
    [ -e "$run_dir/$file" ] || fail "$run_dir/$file missing"
  done
  echo "  outputs: $(find "$run_dir" -mindepth 1 -maxdepth 1 -printf '%f\n' | sort | tr '\n' ' ')"
  echo "  timesteps in steps.csv up to $(last_timestep "$run_dir/steps.csv"), $(($(wc -l <"$run_dir/episodes.csv") - 1)) episodes in episodes.csv"
}

step "tools"
podman_prepare "$W"

step "images"
if [ "$rebuild" = 1 ] || ! podman image exists "localhost/sam-server:$tag" || ! podman image exists "localhost/sam-learner:$tag"; then
  podman_base_image "$W"
  podman_build_images "$repo" "$W" "$tag"
  cd "$repo"
else
  for image in sam-server sam-learner; do
    echo "reusing localhost/$image:$tag, built $(podman image inspect "localhost/$image:$tag" --format '{{.Created}}' | cut -c1-19) from commit $(image_revision "localhost/$image:$tag")"
  done
  echo "(HEAD is $(git -C "$repo" rev-parse HEAD); --rebuild builds them from it)"
fi
cd "$repo"

kube=$W/kube
network=samkube
cleanup() {
  podman pod rm -f -t 5 sam-learner sam-env-pod-0 sam-env-pod-1 >/dev/null 2>&1 || true
  podman network rm -f "$network" >/dev/null 2>&1 || true
  podman volume rm -f sam-runs >/dev/null 2>&1 || true
  if [ -f "$W/compose/compose.yaml" ]; then
    podman-compose -p samcompose -f "$W/compose/compose.yaml" down -t 5 >/dev/null 2>&1 || true
  fi
}
trap cleanup EXIT
cleanup

step "manifests rewritten for podman kube play"
rm -rf "$kube" && mkdir -p "$kube/secrets/sam-token"
# The Secret sam-token of the manifests' comments, as the directory its volume would mount.
openssl rand -hex 32 >"$kube/secrets/sam-token/token"
chmod 0400 "$kube/secrets/sam-token/token" && chmod 0500 "$kube/secrets/sam-token"
/usr/bin/python3 scripts/containers/kube_for_podman.py --out "$kube/played" --replicas 2 \
  --secret-dir "$kube/secrets" --image-tag "$tag" --learner-flags "${budget[*]}" \
  docker/k8s/env-server.yaml docker/k8s/learner-job.yaml
aliases=$(sed 's/^/--network '"$network"':alias=/' "$kube/played/env-server.yaml.aliases" | tr '\n' ' ')
[ -n "$aliases" ] || fail "env-server.yaml has no headless Service to play"

step "env servers: Deployment sam-env, 2 replicas, behind the headless Service sam-env"
podman network create "$network" >/dev/null
# shellcheck disable=SC2086  # one --network NET:alias=NAME per Service
timed "kube play env-server.yaml" podman kube play -q $aliases "$kube/played/env-server.yaml" >/dev/null
pod_ip() { podman inspect "$(podman pod inspect "$1" --format '{{.InfraContainerID}}')" \
  --format "{{(index .NetworkSettings.Networks \"$network\").IPAddress}}"; }
servers=()
for pod in sam-env-pod-0 sam-env-pod-1; do servers+=("$(pod_ip "$pod"):50051"); done
echo "pods: sam-env-pod-0 ${servers[0]}, sam-env-pod-1 ${servers[1]}"
timed "both pods ready (gRPC health SERVING)" \
  /usr/bin/python3 scripts/containers/grpc_probe.py --wait 60 --token-file "$kube/secrets/sam-token/token" "${servers[@]}"
podman run --rm --network "$network" --entrypoint /bin/sh "localhost/sam-learner:$tag" -c \
  'echo "sam-env resolves to: $(getent ahostsv4 sam-env | awk "{print \$1}" | sort -u | paste -sd" " -)"'

step "learner Job: $budget_total transitions against the Service's servers"
timed "kube play learner-job.yaml" podman kube play -q --network "$network" "$kube/played/learner-job.yaml" >/dev/null
learner=sam-learner-sam-learner
runs=$(podman volume inspect sam-runs --format '{{.Mountpoint}}')/large-columns
started() { [[ "$(container_state "$1")" =~ ^(running|exited)$ ]]; }
wait_for 120 "the learner container starting after its init container" started "$learner"
echo "init container find-env-servers wrote --servers $(podman exec "$learner" cat /shared/servers 2>/dev/null ||
  echo '(not readable: the learner already ended)')"
t0=$(date +%s)
wait_for 600 "the learner reaching timestep $mid_run_timestep" reached "$runs/steps.csv" "$mid_run_timestep" "$learner"
exited "$learner" && { podman logs --tail 30 "$learner"; fail "the learner ended before the mid-run deletion"; }

lost_at=$(last_timestep "$runs/steps.csv")
step "delete server pod sam-env-pod-1 at timestep $lost_at of the learner"
stop_server sam-env-pod-1 pod sam-env-pod-1-sam-env-server
podman pod rm sam-env-pod-1 >/dev/null
echo "deleted; podman has no Deployment controller, so no replacement starts (Kubernetes would start one," \
  "which this learner would not use: its server list is fixed when it starts)"
wait_for 900 "the learner finishing" exited "$learner"
times+=("learner Job, $budget_total transitions: $(($(date +%s) - t0)) s after its init container")

step "learner Job finished with nothing lost"
check_learner "$learner" "$runs"
rate_after_loss "$runs/steps.csv" "$lost_at"
stop_server sam-env-pod-0 pod sam-env-pod-0-sam-env-server

step "teardown"
podman kube down "$kube/played/learner-job.yaml" >/dev/null
podman pod rm sam-env-pod-0 >/dev/null
podman network rm "$network" >/dev/null
podman volume rm sam-runs >/dev/null
left=$(podman pod ps -q | wc -l)
echo "pods left: $left"
[ "$left" = 0 ] || fail "pods remain after teardown"

step "compose: docker/compose.yaml with 2 servers and a learner"
compose=$W/compose
rm -rf "$compose" && mkdir -p "$compose"
/usr/bin/python3 - docker/compose.yaml "$compose/compose.yaml" "$tag" "${budget[*]}" <<'EOF'
import sys, yaml
source, target, tag, budget = sys.argv[1:5]
project = yaml.safe_load(open(source))
services = project["services"]
servers = [name for name, s in services.items() if s["image"].startswith("sam-server")]
kept, dropped = servers[:2], servers[2:]
for name in dropped:
    del services[name]
learner = services["learner"]
command = learner["command"]
command[command.index("--servers") + 1] = ",".join(f"{name}:50051" for name in kept)
command += budget.split()
learner["depends_on"] = {name: learner["depends_on"][name] for name in kept}
for service in services.values():
    service.pop("build", None)  # the images are built already
    service["image"] = "localhost/" + service["image"].split(":")[0] + ":" + tag
open(target, "w").write(yaml.safe_dump(project, sort_keys=False))
print(f"{source}: servers {', '.join(kept)} kept, {', '.join(dropped)} dropped; images :{tag}, no build; "
      f"learner {' '.join(command)}")
EOF
timed "podman-compose up" podman-compose -p samcompose -f "$compose/compose.yaml" up -d >"$compose/up.log" 2>&1 ||
  { tail -20 "$compose/up.log"; fail "podman-compose up failed"; }
learner=samcompose_learner_1
runs=$compose/runs/large-columns
t0=$(date +%s)
wait_for 600 "the compose learner reaching timestep $mid_run_timestep" reached "$runs/steps.csv" "$mid_run_timestep" "$learner"
exited "$learner" && { podman logs --tail 30 "$learner"; fail "the compose learner ended before the mid-run stop"; }
lost_at=$(last_timestep "$runs/steps.csv")
step "stop server env-b at timestep $lost_at of the learner"
stop_server samcompose_env-b_1 container samcompose_env-b_1
wait_for 900 "the compose learner finishing" exited "$learner"
times+=("compose learner, $budget_total transitions: $(($(date +%s) - t0)) s")
step "compose learner finished with nothing lost"
check_learner "$learner" "$runs"
rate_after_loss "$runs/steps.csv" "$lost_at"
stop_server samcompose_env-a_1 container samcompose_env-a_1
podman-compose -p samcompose -f "$compose/compose.yaml" down -t 5 >/dev/null 2>&1
echo "containers left: $(podman ps -aq --filter label=io.podman.compose.project=samcompose | wc -l)"

print_times
echo "check_kube: all checks passed"
