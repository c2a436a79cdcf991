# The training loop, checkpoints and evaluation.
add_library(sam_training STATIC checkpoint.cpp trainer.cpp evaluation.cpp)
target_include_directories(sam_training PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_training PUBLIC sam_q_networks sam_vector_env sam_learner_outputs sam_learner_config sam_replay
                      nlohmann_json::nlohmann_json spdlog::spdlog)
