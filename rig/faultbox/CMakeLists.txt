# hil-faultbox: the fault insertion unit on the CAN wire (docs/operating.md, "The fault box").
# Its CAN fault logic, pure (can_fault_stage.hpp).
add_library(hil_can_fault_stage STATIC can_fault_stage.cpp)
target_include_directories(hil_can_fault_stage PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_can_fault_stage PUBLIC hil_scenario hil_can_codec)

add_executable(hil-faultbox faultbox_main.cpp)
target_link_libraries(hil-faultbox PRIVATE hil_can_fault_stage hil_node hil_can_bus hil_params_loader hil_scenario
                      CLI11::CLI11)
set_target_properties(hil-faultbox PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
