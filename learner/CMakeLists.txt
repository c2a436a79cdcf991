# The learner: double DQN on spatial action maps (sam_learner), evaluation (sam_eval), and
# the pictures. LibTorch is included by few translation units (sam_learner_torch) only.
if(SAM_BUILD_LEARNER)
  find_package(Torch REQUIRED)
  find_package(yaml-cpp REQUIRED)

  # Config, replay, logging: no LibTorch.
  add_library(sam_learner_core STATIC
    learner_config.cpp
    replay_buffer.cpp
    q_function.cpp
    network_shape.cpp
  )
  target_include_directories(sam_learner_core PUBLIC ${SAM_SOURCE_ROOT})
  target_link_libraries(sam_learner_core PUBLIC sam_sim yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog)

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
endif()
