# Learner tests: CPU, small networks, real objects.
if(SAM_BUILD_LEARNER AND TARGET sam_learner_torch)
  find_package(Torch REQUIRED)  # imported targets are directory-scoped
  add_executable(sam_learner_torch_tests dqn_torch_test.cpp)
  target_link_libraries(sam_learner_torch_tests PRIVATE sam_learner_torch GTest::gtest_main)
  gtest_discover_tests(sam_learner_torch_tests DISCOVERY_TIMEOUT 60)
endif()
