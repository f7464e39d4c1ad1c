# hil-master and hil-speed-controller: thin shells that wire the control laws to DDS, CAN and a
# clock (docs/operating.md).
add_library(hil_master_node STATIC master_node.cpp)
target_link_libraries(hil_master_node PUBLIC hil_node hil_mission hil_diving_controller hil_sensor_voter hil_idl)
add_executable(hil-master master_main.cpp)
target_link_libraries(hil-master PRIVATE hil_master_node)

add_library(hil_speed_controller_node STATIC speed_controller_node.cpp)
target_link_libraries(hil_speed_controller_node PUBLIC hil_node hil_winch_speed_loop hil_winch_supervisor hil_winch_units
                      hil_idl)
add_executable(hil-speed-controller speed_controller_main.cpp)
target_link_libraries(hil-speed-controller PRIVATE hil_speed_controller_node)
set_target_properties(hil-master hil-speed-controller PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
