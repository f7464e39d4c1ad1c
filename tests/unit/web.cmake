# Unit tests of the web panel (rig/web). Included from tests/CMakeLists.txt.
if(NOT TARGET hil_panel_server)
  return()
endif()
include(GoogleTest)
# The protocol: every client message checked, bad input refused with a reason; the JSON sent.
add_executable(panel_protocol_test ${CMAKE_CURRENT_LIST_DIR}/panel_protocol_test.cpp)
target_link_libraries(panel_protocol_test PRIVATE hil_panel_protocol GTest::gtest_main)
gtest_discover_tests(panel_protocol_test PROPERTIES LABELS unit)
# The server over loopback TCP: files, Origin check, operators' tokens, broadcast, limits, the
# message rate (a flooding client against an operator), TLS (https, wss, loopback only without
# it, bad certificates), shutdown.
add_executable(panel_server_test ${CMAKE_CURRENT_LIST_DIR}/panel_server_test.cpp)
target_link_libraries(panel_server_test PRIVATE hil_panel_server hil_clock OpenSSL::SSL OpenSSL::Crypto GTest::gtest_main)
gtest_discover_tests(panel_server_test PROPERTIES LABELS unit)

# The Foxglove WebSocket (rig/web/foxglove_server.hpp).
add_executable(foxglove_server_test ${CMAKE_CURRENT_LIST_DIR}/foxglove_server_test.cpp)
target_link_libraries(foxglove_server_test PRIVATE hil_foxglove_server hil_clock nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(foxglove_server_test PROPERTIES LABELS unit)

# The operators file: names, tokens and digests; every malformed file refused naming its key.
add_executable(panel_operators_test ${CMAKE_CURRENT_LIST_DIR}/panel_operators_test.cpp)
target_link_libraries(panel_operators_test PRIVATE hil_panel_operators GTest::gtest_main)
gtest_discover_tests(panel_operators_test PROPERTIES LABELS unit)
