# Q-networks, the double-DQN update and TorchScript policies: the only LibTorch translation units.
add_library(sam_q_networks STATIC
  q_function.cpp
  device.cpp
  networks.cpp
  dqn_math.cpp
  dqn_agent.cpp
  torchscript_policy.cpp
  weight_health.cpp
)
target_include_directories(sam_q_networks PUBLIC ${SAM_SOURCE_ROOT})
target_include_directories(sam_q_networks SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
target_link_libraries(sam_q_networks PUBLIC sam_learner_config sam_replay ${TORCH_LIBRARIES} PRIVATE sam_files)
