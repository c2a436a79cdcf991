# The command-line tools: they parse flags and call the libraries.
add_executable(sam_learner sam_learner_main.cpp)
target_link_libraries(sam_learner PRIVATE sam_training sam_cli)
add_executable(sam_eval sam_eval_main.cpp)
target_link_libraries(sam_eval PRIVATE sam_training sam_cli)
add_executable(sam_learner_benchmark learner_benchmark_main.cpp)
target_link_libraries(sam_learner_benchmark PRIVATE sam_q_networks sam_cli)
# Built into build/learner/, where scripts/run.sh, the docs and users' scripts have always found them.
set_target_properties(sam_learner sam_eval sam_learner_benchmark PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                                            ${CMAKE_BINARY_DIR}/learner)
