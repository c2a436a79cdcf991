# The training run and its parts (actor loop, learner step, run logger, progress line, the run's
# environments file), checkpoints and evaluation.
add_library(sam_training STATIC actor_loop.cpp learner_step.cpp run_logger.cpp progress_line.cpp run_environments.cpp
            checkpoint.cpp trainer.cpp evaluation.cpp policy_behaviour.cpp)
target_include_directories(sam_training PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_training PUBLIC sam_q_networks sam_vector_env sam_learner_outputs sam_learner_config sam_replay
                      nlohmann_json::nlohmann_json spdlog::spdlog)
