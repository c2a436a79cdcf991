# The tools as a user meets them: sam_env_tool's pictures and lines, sam_bench_env's and
# sam_fidelity_probe's JSON.
add_test(NAME sim.tools COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_test.sh
         $<TARGET_FILE:sam_env_tool> $<TARGET_FILE:sam_bench_env> $<TARGET_FILE:sam_fidelity_probe>)

# The fidelity statistics (scripts/fidelity/fidelity_records.py) on our probe's records.
add_test(NAME sim.fidelity_records
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fidelity_records_test.py $<TARGET_FILE:sam_fidelity_probe>)

# Two builds on the same recorded cases (scripts/fidelity/compare_builds.py), here one build twice.
add_test(NAME sim.compare_builds
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/compare_builds_test.py $<TARGET_FILE:sam_fidelity_probe>)

# The state and reward side by side (scripts/fidelity/compare_task.py): our probe's task mode and
# made-up records of the authors' side.
add_test(NAME sim.compare_task
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/compare_task_test.py $<TARGET_FILE:sam_fidelity_probe>)

# The side-by-side harness's arithmetic (scripts/fidelity/compare.py) on made-up records.
add_test(NAME sim.compare COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/compare_test.py)

# Two simulations timed in turns (scripts/fidelity/interleave.py), on real paced runs of our probe.
add_test(NAME sim.interleave
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/interleave_test.py $<TARGET_FILE:sam_fidelity_probe>)
set_tests_properties(sim.interleave PROPERTIES TIMEOUT 120)
