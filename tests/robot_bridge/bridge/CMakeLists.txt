# The bridge's host side: clock, station pool, and the bridge served over a real
# loopback gRPC server (the contract, the safety stops, sam_robot_bridge's main) with recording
# stations (test doubles of a station).
add_executable(sam_bridge_tests
  bridge_contract_test.cpp
  bridge_safety_stop_test.cpp
  clock_test.cpp
  recording_station.cpp
  robot_bridge_host_test.cpp
  station_pool_test.cpp)
target_link_libraries(sam_bridge_tests PRIVATE sam_bridge sam_server_test_support GTest::gtest_main)
gtest_discover_tests(sam_bridge_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS robot_bridge)
