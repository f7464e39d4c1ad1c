include(GoogleTest)
# A unit test of one source file: hil_unit_test(NAME SOURCE LIBRARY...) builds NAME_test from
# unit/SOURCE, links it to the libraries and GoogleTest, and registers its tests as NAME.* with
# the label unit.
function(hil_unit_test name source)
  add_executable(${name}_test ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/unit/${source})
  target_link_libraries(${name}_test PRIVATE ${ARGN} GTest::gtest_main)
  gtest_discover_tests(${name}_test TEST_PREFIX ${name}. PROPERTIES LABELS unit)
endfunction()
include(unit/params_loader.cmake)
include(unit/report.cmake)
include(unit/model.cmake)
include(unit/record.cmake)
include(unit/faults.cmake)
if(HIL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
# Tests that run the rig or a node take DDS domains no other test on the host holds: hil-rig
# leases one when no --domain is given, and a script test runs under hil-domain-lease, which
# leases and puts the id in place of {domain} (interfaces/dds/domain_lease.hpp). The CAN UDP
# ports follow from the domain. So several ctest jobs and build trees run side by side.
set(HIL_LEASE $<TARGET_FILE:hil-domain-lease>)
include(system/system.cmake)
# The interfaces' tests, each area in its own file.
include(unit/time.cmake)
include(unit/dds.cmake OPTIONAL)
include(unit/can.cmake OPTIONAL)
include(interop/interop.cmake OPTIONAL)
include(vm/vm.cmake OPTIONAL)
# The distributed rig (each area in its own file).
include(unit/node.cmake OPTIONAL)
include(unit/monitor.cmake OPTIONAL)
include(unit/simulator_node.cmake OPTIONAL)
include(system/rig.cmake OPTIONAL)
include(system/record.cmake OPTIONAL)
# Robustness of the verdict: a full disk, forgers, outside traffic, paused and stopped nodes.
include(system/robustness.cmake OPTIONAL)
include(swap/swap.cmake OPTIONAL)
include(system/netns.cmake OPTIONAL)
include(vm/rig_vm.cmake OPTIONAL)
# The web panel (protocol and server unit tests; the browser tests).
include(unit/web.cmake OPTIONAL)
include(browser/browser.cmake OPTIONAL)
# The fuzz targets (HIL_FUZZ) and, in every build, the replay of their corpora.
add_subdirectory(fuzz)
