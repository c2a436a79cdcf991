add_executable(files_atomic_file_test atomic_file_test.cpp)
target_link_libraries(files_atomic_file_test PRIVATE sam_files GTest::gtest GTest::gtest_main)
gtest_discover_tests(files_atomic_file_test TEST_PREFIX "files." DISCOVERY_TIMEOUT 60)
