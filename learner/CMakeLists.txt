# The learner: double DQN on spatial action maps (sam_learner), evaluation (sam_eval), and
# the pictures. LibTorch is included by few translation units (sam_learner_torch) only.
if(SAM_BUILD_LEARNER)
  find_package(Torch REQUIRED)
  find_package(yaml-cpp REQUIRED)
  find_package(ZLIB REQUIRED)

  # Config, replay, logging, pictures: no LibTorch.
  add_library(sam_learner_core STATIC
    learner_config.cpp
    config_loading.cpp
    replay_buffer.cpp
    q_function.cpp
    network_shape.cpp
    training_state.cpp
    crc32c.cpp
    durable_files.cpp
    tensorboard_writer.cpp
    metrics_log.cpp
    q_map_picture.cpp
    episode_video.cpp
  )
  target_include_directories(sam_learner_core PUBLIC ${SAM_SOURCE_ROOT})
  target_link_libraries(sam_learner_core PUBLIC sam_sim sam_pictures yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog ZLIB::ZLIB
                        opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)

  # Networks, the DQN update and TorchScript: the only LibTorch translation units.
  add_library(sam_learner_torch STATIC
    device.cpp
    networks.cpp
    dqn_math.cpp
    dqn_agent.cpp
    torchscript_policy.cpp
  )
  target_include_directories(sam_learner_torch PUBLIC ${SAM_SOURCE_ROOT})
  target_include_directories(sam_learner_torch SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
  target_link_libraries(sam_learner_torch PUBLIC sam_learner_core ${TORCH_LIBRARIES})

  # Environment instances: in-process threads, or remote servers through sam_env_client.
  add_library(sam_vector_env STATIC vector_env.cpp in_process_vector_env.cpp remote_vector_env.cpp)
  target_include_directories(sam_vector_env PUBLIC ${SAM_SOURCE_ROOT})
  target_link_libraries(sam_vector_env PUBLIC sam_sim sam_env_client sam_concurrency Threads::Threads spdlog::spdlog)

  # Training loop, checkpoints, evaluation.
  add_library(sam_training STATIC checkpoint.cpp trainer.cpp evaluation.cpp)
  target_include_directories(sam_training PUBLIC ${SAM_SOURCE_ROOT})
  target_link_libraries(sam_training PUBLIC sam_learner_torch sam_vector_env sam_learner_core)

  add_executable(sam_learner sam_learner_main.cpp)
  target_link_libraries(sam_learner PRIVATE sam_training CLI11::CLI11)
  add_executable(sam_eval sam_eval_main.cpp)
  target_link_libraries(sam_eval PRIVATE sam_training CLI11::CLI11)
  add_executable(sam_learner_benchmark learner_benchmark_main.cpp)
  target_link_libraries(sam_learner_benchmark PRIVATE sam_learner_torch CLI11::CLI11)
endif()
