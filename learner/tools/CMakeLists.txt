# The command-line tools: they parse flags and call the libraries.
add_executable(sam_learner sam_learner_main.cpp)
target_link_libraries(sam_learner PRIVATE sam_training sam_cli)
add_executable(sam_eval sam_eval_main.cpp)
target_link_libraries(sam_eval PRIVATE sam_training sam_cli)
add_executable(sam_learner_benchmark learner_benchmark_main.cpp)
target_link_libraries(sam_learner_benchmark PRIVATE sam_q_networks sam_cli)
# Seeded minibatches shared by sam_train_step_probe and the test against the authors' trainer.
add_library(sam_seeded_train_batches STATIC seeded_train_batches.cpp)
target_link_libraries(sam_seeded_train_batches PUBLIC sam_replay)
add_executable(sam_train_step_probe train_step_probe_main.cpp)
target_link_libraries(sam_train_step_probe PRIVATE sam_q_networks sam_seeded_train_batches sam_cli)
# Built into build/learner/, where scripts/run.sh, the docs and users' scripts have always found them.
set_target_properties(sam_learner sam_eval sam_learner_benchmark sam_train_step_probe
                      PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/learner)
