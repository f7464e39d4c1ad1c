add_executable(time_test unit/time_test.cpp)
target_link_libraries(time_test PRIVATE hil_clock GTest::gtest_main)
gtest_discover_tests(time_test PROPERTIES LABELS unit)

add_executable(time_deadline_test unit/time_deadline_test.cpp)
target_link_libraries(time_deadline_test PRIVATE hil_clock GTest::gtest_main)
gtest_discover_tests(time_deadline_test PROPERTIES LABELS unit)

add_executable(time_step_clock_test unit/time_step_clock_test.cpp)
target_link_libraries(time_step_clock_test PRIVATE hil_clock GTest::gtest_main)
gtest_discover_tests(time_step_clock_test PROPERTIES LABELS unit)

# No clock read outside interfaces/time, anywhere in the tree's C++ (tests included).
add_test(NAME no_clock_reads COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/no_clock_reads.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(no_clock_reads PROPERTIES LABELS unit)
