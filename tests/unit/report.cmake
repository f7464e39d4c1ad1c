# Unit tests of the reporting library hil_report (rig/report). Included from tests/CMakeLists.txt.
# The RenderPng tests need gnuplot (Debian package gnuplot-nox) on PATH and fail without it.
include(GoogleTest)
if(NOT TARGET GTest::gtest_main)
  find_package(GTest REQUIRED)
endif()

add_executable(report_test ${CMAKE_CURRENT_LIST_DIR}/report_test.cpp)
target_link_libraries(report_test PRIVATE hil_report GTest::gtest_main)
gtest_discover_tests(report_test PROPERTIES LABELS unit)

# The run report (rig/report/run_report.*): HTML page, figures, index. The figure test needs
# gnuplot on PATH like the RenderPng tests above.
add_executable(run_report_test ${CMAKE_CURRENT_LIST_DIR}/run_report_test.cpp)
target_link_libraries(run_report_test PRIVATE hil_run_report hil_report GTest::gtest_main)
gtest_discover_tests(run_report_test PROPERTIES LABELS unit)
