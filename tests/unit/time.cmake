add_executable(time_test unit/time_test.cpp)
target_link_libraries(time_test PRIVATE hil_clock GTest::gtest_main)
gtest_discover_tests(time_test PROPERTIES LABELS unit)

add_executable(time_deadline_test unit/time_deadline_test.cpp)
target_link_libraries(time_deadline_test PRIVATE hil_clock GTest::gtest_main)
gtest_discover_tests(time_deadline_test PROPERTIES LABELS unit)

add_executable(time_step_clock_test unit/time_step_clock_test.cpp)
target_link_libraries(time_step_clock_test PRIVATE hil_clock GTest::gtest_main)
gtest_discover_tests(time_step_clock_test PROPERTIES LABELS unit)
