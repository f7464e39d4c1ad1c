# hil-master and hil-speed-controller: thin shells that wire the control laws to DDS, CAN and a
# clock (docs/operating.md).
add_executable(hil-master master_main.cpp)
target_link_libraries(hil-master PRIVATE hil_node hil_mission hil_sync_control hil_idl)

add_executable(hil-speed-controller speed_controller_main.cpp)
target_link_libraries(hil-speed-controller PRIVATE hil_node hil_speed_control hil_winch_units hil_idl)
set_target_properties(hil-master hil-speed-controller PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
