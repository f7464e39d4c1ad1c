# hil-simulator: wires the plant model to DDS, CAN and a clock (docs/operating.md).
add_executable(hil-simulator simulator_main.cpp)
target_link_libraries(hil-simulator PRIVATE hil_node hil_plant hil_winch_units hil_sensors hil_scenario hil_idl
                      nlohmann_json::nlohmann_json)
set_target_properties(hil-simulator PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
