# hil-simulator: wires the plant model to DDS, CAN and a clock (docs/operating.md).
# The eight simulated CANopen drives on a CAN bus: frames, answers, log, bus load.
add_library(hil_drive_bank STATIC drive_bank.cpp)
target_include_directories(hil_drive_bank PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_drive_bank PUBLIC hil_node hil_can_bus)

# The drives' feedback-to-command latency in real time (hil-simulator --latency-out).
add_library(hil_latency_probe STATIC latency_probe.cpp)
target_include_directories(hil_latency_probe PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_latency_probe PUBLIC hil_can_codec nlohmann_json::nlohmann_json)

# The plant, its sensors and the winch brakes as the node steps them; its DDS samples.
add_library(hil_simulated_plant STATIC simulated_plant.cpp)
target_include_directories(hil_simulated_plant PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_simulated_plant PUBLIC hil_plant hil_sensors hil_fault_injector hil_winch_units hil_scenario hil_idl
                      hil_drive_bank hil_clock)

# Which periodic publications fall due at a step of the loop.
add_library(hil_publication_schedule STATIC publication_schedule.cpp)
target_include_directories(hil_publication_schedule PUBLIC ${PROJECT_SOURCE_DIR})

# The node: the components wired to DDS, CAN and the clock.
add_library(hil_simulator_node STATIC simulator_node.cpp)
target_link_libraries(hil_simulator_node PUBLIC hil_simulated_plant hil_drive_bank hil_latency_probe hil_publication_schedule
                      hil_node
                      hil_idl nlohmann_json::nlohmann_json)

add_executable(hil-simulator simulator_main.cpp)
target_link_libraries(hil-simulator PRIVATE hil_simulator_node hil_params_loader hil_scenario)
set_target_properties(hil-simulator PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
