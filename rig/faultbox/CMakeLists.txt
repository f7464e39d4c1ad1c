# hil-faultbox: the fault insertion unit on the CAN wire and the DDS bridge (docs/operating.md,
# "The fault box").
# Its CAN fault logic, pure (can_fault_stage.hpp).
add_library(hil_can_fault_stage STATIC can_fault_stage.cpp)
target_include_directories(hil_can_fault_stage PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_can_fault_stage PUBLIC hil_scenario hil_can_codec)

# Its DDS fault logic, pure (dds_fault_stage.hpp).
add_library(hil_dds_fault_stage STATIC dds_fault_stage.cpp)
target_include_directories(hil_dds_fault_stage PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_dds_fault_stage PUBLIC hil_scenario)
target_include_directories(hil_dds_fault_stage PUBLIC $<TARGET_PROPERTY:hil_idl,INTERFACE_INCLUDE_DIRECTORIES>)
# The bridge between the plant's DDS domain and the cabinet's (dds_bridge.hpp).
add_library(hil_dds_bridge STATIC dds_bridge.cpp)
target_link_libraries(hil_dds_bridge PUBLIC hil_dds_fault_stage hil_dds hil_clock PRIVATE spdlog::spdlog)

add_executable(hil-faultbox faultbox_main.cpp)
target_link_libraries(hil-faultbox PRIVATE hil_can_fault_stage hil_dds_bridge hil_node hil_can_bus hil_params_loader hil_scenario
                      CLI11::CLI11)
set_target_properties(hil-faultbox PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
