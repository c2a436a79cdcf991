add_executable(cli_number_checks_test number_checks_test.cpp)
target_link_libraries(cli_number_checks_test PRIVATE sam_cli GTest::gtest GTest::gtest_main)
gtest_discover_tests(cli_number_checks_test TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60)
