# What every node shell shares: the common command line, signals, logging, the lockstep protocol,
# the CAN receive thread and health publishing.
add_library(hil_alarm STATIC alarm.cpp)
target_link_libraries(hil_alarm PUBLIC hil_dds hil_dds_writer_thread hil_clock spdlog::spdlog)

add_library(hil_node STATIC node.cpp lockstep.cpp can_thread.cpp health.cpp)
target_link_libraries(hil_node PUBLIC hil_alarm hil_dds hil_dds_writer_thread hil_dds_reader_thread hil_can_bus hil_clock hil_params_loader hil_scenario CLI11::CLI11
                      spdlog::spdlog)

# The version and the git commit every binary reports (build_info.hpp). The values' source is
# generated at every build by build_info.cmake, which rewrites it only when the commit (or the
# version) changed: the commit stays current without re-running cmake, and an unchanged tree
# recompiles and relinks nothing.
set(HIL_BUILD_INFO_CPP ${CMAKE_CURRENT_BINARY_DIR}/build_info_values.cpp)
add_custom_target(hil_build_info_values
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION} -DOUT=${HIL_BUILD_INFO_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/build_info.cmake
  BYPRODUCTS ${HIL_BUILD_INFO_CPP}
  COMMENT "build info: version ${PROJECT_VERSION} and the git commit"
  VERBATIM)
add_library(hil_build_info STATIC ${HIL_BUILD_INFO_CPP})
add_dependencies(hil_build_info hil_build_info_values)
target_include_directories(hil_build_info PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_node PUBLIC hil_build_info)
