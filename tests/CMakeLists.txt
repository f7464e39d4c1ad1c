include(GoogleTest)
include(unit/params_loader.cmake)
include(unit/report.cmake)
include(unit/model.cmake)
include(unit/record.cmake)
if(HIL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
include(system/system.cmake)
# Issue 3: the interfaces' tests, each area in its own file.
include(unit/time.cmake)
include(unit/dds.cmake OPTIONAL)
include(unit/can.cmake OPTIONAL)
include(interop/interop.cmake OPTIONAL)
include(vm/vm.cmake OPTIONAL)
# Issue 4: the distributed rig (each area in its own file).
include(unit/node.cmake OPTIONAL)
include(system/rig.cmake OPTIONAL)
include(system/record.cmake OPTIONAL)
# Issue 16: a verdict that can be trusted (robustness against the disk, forgers and outside traffic).
include(system/robustness.cmake OPTIONAL)
include(swap/swap.cmake OPTIONAL)
include(system/netns.cmake OPTIONAL)
include(vm/rig_vm.cmake OPTIONAL)
# Issue 5: the web panel (protocol and server unit tests; the browser tests).
include(unit/web.cmake OPTIONAL)
include(browser/browser.cmake OPTIONAL)
# Issue 16: the fuzz targets (HIL_FUZZ) and, in every build, the replay of their corpora.
add_subdirectory(fuzz)
