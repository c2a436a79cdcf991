# The learner: double DQN on spatial action maps (sam_learner), evaluation (sam_eval). One folder
# per library; LibTorch is included by the translation units of q_networks/ only.
if(SAM_BUILD_LEARNER)
  find_package(Torch REQUIRED)
  find_package(yaml-cpp REQUIRED)
  find_package(ZLIB REQUIRED)

  add_subdirectory(config)
  add_subdirectory(replay)
  add_subdirectory(outputs)
  add_subdirectory(q_networks)
  add_subdirectory(vector_env)
  add_subdirectory(training)
  add_subdirectory(tools)
endif()
