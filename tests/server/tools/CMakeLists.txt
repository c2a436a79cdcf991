# The tools as a user meets them: sam_env_tool's pictures and lines, sam_bench_env's and
# sam_fidelity_probe's JSON.
add_test(NAME sim.tools COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_test.sh
         $<TARGET_FILE:sam_env_tool> $<TARGET_FILE:sam_bench_env> $<TARGET_FILE:sam_fidelity_probe>)
