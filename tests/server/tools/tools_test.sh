#!/usr/bin/env bash
# sam_env_tool writes both pictures per step and one line per step; sam_bench_env prints one
# JSON line per environment with every field; sam_fidelity_probe one JSON record per action; bad
# flags and inputs fail with a message and exit code 2.
set -euo pipefail
tool=$1 bench=$2 probe=$3
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

"$tool" --env SmallColumns --seed 1 --steps 3 --out "$out/random" > "$out/random.txt"
[ "$(grep -c '^step ' "$out/random.txt")" -eq 3 ]
for k in 0000 0001 0002; do
  [ -s "$out/random/step${k}_state.png" ] && [ -s "$out/random/step${k}_scene.png" ]
done
"$tool" --env SmallEmpty --steps 5 --actions 2352,2400,100 --out "$out/scripted" > "$out/scripted.txt"
grep -q '^step   0 action  2352' "$out/scripted.txt"
grep -q '^step   2 action   100' "$out/scripted.txt"
"$tool" --forward --steps 2 --out "$out/forward" | grep -q 'action  2352'
# The exit code of a command that must fail; 0 when it did not fail.
exit_code() { local status=0; "$@" > /dev/null || status=$?; echo "$status"; }
[ "$(exit_code "$tool" --actions 1,x --out "$out/bad" 2> "$out/bad.txt")" -eq 2 ]
grep -q "'x' is not an integer" "$out/bad.txt"
[ "$(exit_code "$tool" --actions 99999 --out "$out/bad" 2> "$out/bad2.txt")" -eq 2 ]
grep -q "outside \[0, 9216)" "$out/bad2.txt"
[ "$(exit_code "$tool" --no-such-flag 2> "$out/bad3.txt")" -eq 2 ]
grep -q -- "--no-such-flag" "$out/bad3.txt"

"$bench" --env SmallEmpty --env LargeDivider --steps 5 > "$out/bench.txt"
[ "$(wc -l < "$out/bench.txt")" -eq 2 ]
for key in env steps median_step_ms p90_step_ms median_reset_ms physics_ms render_ms mapping_ms paths_ms; do
  grep -q "\"$key\":" "$out/bench.txt"
done
[ "$(exit_code "$bench" --env NoSuchRoom --steps 1 2> "$out/bad4.txt")" -eq 2 ]
grep -q "NoSuchRoom" "$out/bad4.txt"
[ "$(exit_code "$bench" --steps 0 2> "$out/bad5.txt")" -eq 2 ]
grep -q "steps" "$out/bad5.txt"
"$probe" random --env SmallColumns --n 3 --seed 2 > "$out/probe.txt"
[ "$(wc -l < "$out/probe.txt")" -eq 3 ]
for key in action collision distance_m physics_steps cube_displacement_m nonmovement robot_after step_cpu_ms; do
  [ "$(grep -c "\"$key\":" "$out/probe.txt")" -eq 3 ]
done
# Each step's wall time by phase, physics never zero: an action takes physics steps.
number='[0-9][0-9.e+-]*'
[ "$(grep -c "\"phase_ms\":{\"mapping\":$number,\"paths\":$number,\"physics\":$number,\"render\":$number}" \
  "$out/probe.txt")" -eq 3 ]
if grep -q '"physics":0[,}]' "$out/probe.txt"; then echo "a step without physics time"; exit 1; fi
[ "$(exit_code "$probe" cases --cases "$out/no-such-cases.jsonl" 2> "$out/bad6.txt")" -eq 2 ]
grep -q "no-such-cases.jsonl" "$out/bad6.txt"
printf '{"env": "SmallEmpty"}\n' > "$out/cases.jsonl"
[ "$(exit_code "$probe" cases --cases "$out/cases.jsonl" 2> "$out/bad7.txt")" -eq 2 ]
grep -q "cases.jsonl:1 needs" "$out/bad7.txt"
printf 'not json\n' > "$out/cases.jsonl"
[ "$(exit_code "$probe" cases --cases "$out/cases.jsonl" 2> "$out/bad8.txt")" -eq 2 ]
grep -q "cases.jsonl:1 is not JSON" "$out/bad8.txt"
# --keep-world: one world a layout; a later case moves the bodies to its scene's poses and removes
# the cubes its scene lacks (by "cube_ids"); a cube the world lacks loads a new world instead.
room='"room_length_m":1.0,"room_width_m":0.5,"obstacles":[]'
cube() { printf '{"x_m":%s,"y_m":%s,"heading_rad":0}' "$1" "$2"; }
robot='"robot":{"x_m":-0.3,"y_m":0,"heading_rad":0}'
{
  printf '{"env":"SmallEmpty","layout":0,"index":0,"action":2352,"cube_ids":[0,1],"scene":{%s,%s,"cubes":[%s,%s]}}\n' \
    "$room" "$robot" "$(cube 0.3 0.15)" "$(cube 0.3 -0.15)"
  printf '{"env":"SmallEmpty","layout":0,"index":1,"action":2352,"cube_ids":[1],"scene":{%s,%s,"cubes":[%s]}}\n' \
    "$room" "$robot" "$(cube 0.3 -0.15)"
  printf '{"env":"SmallEmpty","layout":0,"index":2,"action":2352,"cube_ids":[1,7],"scene":{%s,%s,"cubes":[%s,%s]}}\n' \
    "$room" "$robot" "$(cube 0.3 -0.15)" "$(cube 0.2 0.15)"
} > "$out/kept.jsonl"
"$probe" cases --cases "$out/kept.jsonl" --straight --keep-world > "$out/kept_out.jsonl"
[ "$(wc -l < "$out/kept_out.jsonl")" -eq 3 ]
sed -n 1p "$out/kept_out.jsonl" | grep -q '"cubes_after":\[\[0,[^]]*\],\[1,'
sed -n 2p "$out/kept_out.jsonl" | grep -q '"cubes_after":\[\[1,[^]]*\]\]'
sed -n 3p "$out/kept_out.jsonl" | grep -q '"cubes_after":\[\[0,[^]]*\],\[1,'
grep -v '"cube_ids":\[1\]' "$out/kept.jsonl" | sed 's/"cube_ids":\[[0-9,]*\],//' > "$out/no_ids.jsonl"
[ "$(exit_code "$probe" cases --cases "$out/no_ids.jsonl" --keep-world 2> "$out/bad11.txt")" -eq 2 ]
grep -q 'no_ids.jsonl:1: --keep-world needs "cube_ids", one integer per cube of the scene (2)' "$out/bad11.txt"
sed 's/"cube_ids":\[0,1\]/"cube_ids":[1,1]/' "$out/kept.jsonl" > "$out/twice.jsonl"
[ "$(exit_code "$probe" cases --cases "$out/twice.jsonl" --keep-world 2> "$out/bad13.txt")" -eq 2 ]
grep -q 'twice.jsonl:1: "cube_ids" names cube 1 twice' "$out/bad13.txt"
[ "$(exit_code "$probe" cases --cases "$out/kept.jsonl" --keep-world --free-run 2> "$out/bad12.txt")" -eq 2 ]
grep -q "excludes" "$out/bad12.txt"
# --set changes the preset: the same seed with the starts kept clear of obstacles is another run.
"$probe" random --env SmallColumns --n 3 --seed 2 --set spawn_clear_of_obstacles=true > "$out/probe_clear.txt"
[ "$(wc -l < "$out/probe_clear.txt")" -eq 3 ]
poses() { grep -o '"robot_after":\[[^]]*\]' "$1"; }
if [ "$(poses "$out/probe.txt")" = "$(poses "$out/probe_clear.txt")" ]; then
  echo "--set spawn_clear_of_obstacles=true changed nothing"; exit 1
fi
[ "$(exit_code "$probe" random --n 1 --set no_such_key=1 2> "$out/bad9.txt")" -eq 2 ]
grep -q "no_such_key" "$out/bad9.txt"
[ "$(exit_code "$probe" random --n 1 --set spawn_clear_of_obstacles 2> "$out/bad10.txt")" -eq 2 ]
grep -q "expected key=value" "$out/bad10.txt"
[ "$(exit_code "$probe" random --n 1 --set =true 2> "$out/bad11.txt")" -eq 2 ]
grep -q "expected key=value" "$out/bad11.txt"
echo "tools test passed"
