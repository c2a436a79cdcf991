# Tests of learner/: CPU, small networks, real objects; one folder per library, mirroring learner/.
if(SAM_BUILD_LEARNER AND TARGET sam_q_networks)
  find_package(Torch REQUIRED)  # imported targets are directory-scoped
  add_subdirectory(config)
  add_subdirectory(replay)
  add_subdirectory(outputs)
  add_subdirectory(q_networks)
  add_subdirectory(vector_env)
  add_subdirectory(training)
  add_subdirectory(tools)
endif()
