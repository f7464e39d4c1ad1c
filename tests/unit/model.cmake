# Unit tests of the plant model, the control laws and the in-process closed loop.
add_executable(model_test ${CMAKE_CURRENT_LIST_DIR}/model_test.cpp)
target_link_libraries(model_test PRIVATE hil_kinematics hil_winch hil_plant hil_sensors
                      hil_winch_test_stand hil_speed_control hil_world GTest::gtest_main)
gtest_discover_tests(model_test PROPERTIES LABELS unit)

add_executable(control_test ${CMAKE_CURRENT_LIST_DIR}/control_test.cpp)
target_link_libraries(control_test PRIVATE hil_speed_control hil_sync_control hil_dive_planner
                      hil_winch_test_stand hil_kinematics GTest::gtest_main)
gtest_discover_tests(control_test PROPERTIES LABELS unit)

# The allocation counter replaces the global operator new: an object library, so every test
# that links it gets the replacements (an archive member would only be pulled in by chance).
add_library(hil_test_alloc_counter OBJECT ${CMAKE_CURRENT_LIST_DIR}/alloc_counter.cpp)
target_include_directories(hil_test_alloc_counter PUBLIC ${PROJECT_SOURCE_DIR})

add_executable(closed_loop_test ${CMAKE_CURRENT_LIST_DIR}/closed_loop_test.cpp)
target_link_libraries(closed_loop_test PRIVATE hil_closed_loop hil_benches hil_test_alloc_counter GTest::gtest_main)
gtest_discover_tests(closed_loop_test PROPERTIES LABELS unit)

# Layer 1's sensor voting against simulated lake sensors and their faults.
add_executable(sensor_voter_test ${CMAKE_CURRENT_LIST_DIR}/sensor_voter_test.cpp)
target_link_libraries(sensor_voter_test PRIVATE hil_sensor_voter hil_test_alloc_counter GTest::gtest_main)
gtest_discover_tests(sensor_voter_test PROPERTIES LABELS unit)

# The controllers' model of the platform against a plant that differs from it.
add_executable(model_mismatch_test ${CMAKE_CURRENT_LIST_DIR}/model_mismatch_test.cpp)
target_link_libraries(model_mismatch_test PRIVATE hil_closed_loop GTest::gtest_main)
gtest_discover_tests(model_mismatch_test PROPERTIES LABELS unit)

# The loop objects hil-master, hil-speed-controller and the in-process loop all step.
add_executable(control_loops_test ${CMAKE_CURRENT_LIST_DIR}/control_loops_test.cpp)
target_link_libraries(control_loops_test PRIVATE hil_diving_controller hil_winch_speed_loop GTest::gtest_main)
gtest_discover_tests(control_loops_test PROPERTIES LABELS unit)

add_executable(winch_units_test ${CMAKE_CURRENT_LIST_DIR}/winch_units_test.cpp)
target_link_libraries(winch_units_test PRIVATE hil_winch_units GTest::gtest_main)
gtest_discover_tests(winch_units_test PROPERTIES LABELS unit)

add_executable(world_test ${CMAKE_CURRENT_LIST_DIR}/world_test.cpp)
target_link_libraries(world_test PRIVATE hil_closed_loop hil_scenario hil_world hil_world_model hil_plant GTest::gtest_main)
gtest_discover_tests(world_test PROPERTIES LABELS unit)
