#!/usr/bin/env bash
# Chaos: one training run against two sam_env_servers on 127.0.0.1 while the servers are killed
# (SIGKILL, no goodbye) and restarted on their ports at random: a bounded number of kills within
# a bounded time, from an explicit seed. At the end it checks that the run finished and that every
# transition is accounted for: the steps of the episodes in episodes.csv (finished and lost) plus
# those of the episodes still in progress in the final checkpoint make the transitions stored,
# and the rows match the checkpoint's finished and lost counts. Loopback only; stops by itself.
# Not part of CI: results go into docs/BENCHMARKS.md ("Chaos").
#
#   scripts/chaos_training.sh [--build-dir build] [--seed 1] [--kills 8] [--transitions 1500]
#                             [--timeout 900] [--out /tmp/sam-chaos]
set -euo pipefail

BUILD=build SEED=1 KILLS=8 TRANSITIONS=1500 TIMEOUT=900 OUT=/tmp/sam-chaos
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) BUILD=$2; shift 2 ;;
    --seed) SEED=$2; shift 2 ;;
    --kills) KILLS=$2; shift 2 ;;
    --transitions) TRANSITIONS=$2; shift 2 ;;
    --timeout) TIMEOUT=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    *) echo "chaos_training.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
SERVER=$BUILD/server/service/sam_env_server
LEARNER=$BUILD/learner/sam_learner
for binary in "$SERVER" "$LEARNER"; do
  [[ -x $binary ]] || { echo "chaos_training.sh: no executable '$binary' (build it, or give --build-dir)" >&2; exit 2; }
done
LEARNING_STARTS=100
rm -rf "$OUT"
mkdir -p "$OUT"
RANDOM=$SEED  # every random choice below comes from this seed

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
PORTS=("$(free_port)" "$(free_port)")
while [[ ${PORTS[0]} == "${PORTS[1]}" ]]; do PORTS[1]=$(free_port); done
PIDS=(0 0)
LEARNER_PID=0

log() { printf '%6.1fs %s\n' "$(($(date +%s%N) / 1000000 - START_MS))e-3" "$*" | tee -a "$OUT/chaos.log"; }
cleanup() {  # only the processes this script started
  for pid in "${PIDS[@]}" "$LEARNER_PID"; do
    if [[ $pid -gt 0 ]] && kill -0 "$pid" 2>/dev/null; then kill -9 "$pid" 2>/dev/null || true; fi
  done
}
trap cleanup EXIT

start_server() {  # $1 = 0 or 1; returns once the port accepts connections (60 s at most)
  "$SERVER" --host 127.0.0.1 --port "${PORTS[$1]}" --max-envs 8 --log-level warn >> "$OUT/server$1.log" 2>&1 &
  PIDS[$1]=$!
  for _ in $(seq 600); do
    if (exec 3<>"/dev/tcp/127.0.0.1/${PORTS[$1]}") 2>/dev/null; then return 0; fi
    sleep 0.1
  done
  echo "chaos_training.sh: server $1 did not start on port ${PORTS[$1]}" >&2
  exit 1
}

START_MS=$(($(date +%s%N) / 1000000))
start_server 0
start_server 1
log "servers on 127.0.0.1:${PORTS[0]} (pid ${PIDS[0]}) and 127.0.0.1:${PORTS[1]} (pid ${PIDS[1]})"
"$LEARNER" --env SmallEmpty --set network=small --set learning_starts=$LEARNING_STARTS \
  --set total_timesteps="$TRANSITIONS" --set batch_size=8 --set replay_buffer_size=4000 \
  --set checkpoint_freq=250 --set inactivity_cutoff=25 --set log_freq_steps=50 --set seed="$SEED" \
  --device cpu --no-progress --out "$OUT/run" \
  --servers "127.0.0.1:${PORTS[0]},127.0.0.1:${PORTS[1]}" --envs-per-server 2 \
  > "$OUT/learner.out" 2> "$OUT/learner.err" &
LEARNER_PID=$!
log "learner pid $LEARNER_PID: $((LEARNING_STARTS + TRANSITIONS)) transitions on 2 servers x 2 instances"

DEADLINE=$((SECONDS + TIMEOUT))
CHAOS_END=$((SECONDS + TIMEOUT / 2))  # leave the run time to finish after the last kill
kills=0
while [[ $kills -lt $KILLS && $SECONDS -lt $CHAOS_END ]] && kill -0 "$LEARNER_PID" 2>/dev/null; do
  sleep "$((2 + RANDOM % 7)).$((RANDOM % 10))"
  kill -0 "$LEARNER_PID" 2>/dev/null || break
  victim=$((RANDOM % 2))
  down="$((RANDOM % 4)).$((RANDOM % 10))"
  kill -9 "${PIDS[$victim]}"
  wait "${PIDS[$victim]}" 2>/dev/null || true
  kills=$((kills + 1))
  log "kill $kills: server $victim (pid ${PIDS[$victim]}), down for ${down} s"
  sleep "$down"
  start_server "$victim"
  log "server $victim back (pid ${PIDS[$victim]})"
done
log "chaos over after $kills kills; waiting for the learner"
while kill -0 "$LEARNER_PID" 2>/dev/null; do
  if [[ $SECONDS -ge $DEADLINE ]]; then
    log "FAIL: the learner did not finish within $TIMEOUT s"
    exit 1
  fi
  sleep 1
done
status=0
wait "$LEARNER_PID" || status=$?
LEARNER_PID=0
log "learner exited with status $status"
[[ $status -eq 0 ]] || { tail -20 "$OUT/learner.out" "$OUT/learner.err" >&2; log "FAIL: learner status $status"; exit 1; }

python3 - "$OUT" "$((LEARNING_STARTS + TRANSITIONS))" "$kills" "$SECONDS" <<'PY' | tee -a "$OUT/chaos.log"
import csv, json, os, sys
out, expected, kills, wall = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
run = os.path.join(out, 'run')
# The summary is the last JSON line of the learner's stdout (its log lines may go there too).
summary = json.loads([l for l in open(os.path.join(out, 'learner.out')) if l.startswith('{')][-1])
latest = open(os.path.join(run, 'checkpoints', 'latest')).read().strip()
state = json.load(open(os.path.join(run, 'checkpoints', latest, 'state.json')))
rows = list(csv.DictReader(open(os.path.join(run, 'episodes.csv'))))
finished = [r for r in rows if r['lost'] == '0']
lost = [r for r in rows if r['lost'] == '1']
row_steps = sum(int(float(r['steps'])) for r in rows)
in_progress = sum(s['episode_steps'] for s in state['slots'] if not s['needs_reset'])
checks = {
    'finished (success file)': os.path.exists(os.path.join(run, 'success')),
    f'transitions {summary["transitions"]} == {expected}': summary['transitions'] == expected == state['timestep'],
    f'steps in episodes.csv {row_steps} + in progress {in_progress} == {expected}': row_steps + in_progress == expected,
    f'finished rows {len(finished)} == episodes {state["episodes"]}': len(finished) == state['episodes'],
    f'lost rows {len(lost)} == lost_episodes {state["lost_episodes"]}': len(lost) == state['lost_episodes'],
    f'the chaos bit: {kills} kills, {len(lost)} lost episodes': kills > 0 and len(lost) > 0,
}
for name, ok in checks.items():
    print(('ok   ' if ok else 'FAIL ') + name)
verdict = all(checks.values())
print(f'chaos: {"PASS" if verdict else "FAIL"}: {expected} transitions, {len(finished)} finished + {len(lost)} lost '
      f'episodes, {kills} server kills, learner wall {summary["wall_s"]:.0f} s, script {wall} s')
sys.exit(0 if verdict else 1)
PY
