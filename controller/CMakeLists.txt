# The pure control laws: no clock, no I/O, no allocation in a step.
add_library(hil_speed_control speed/winch_model.cpp speed/arbfnn_bsmc.cpp speed/pid_speed.cpp
            speed/reference_filter.cpp)
target_include_directories(hil_speed_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_speed_control PUBLIC hil_params)

# Layer 3's supervision of a winch that does not follow its reference (runaway, stall).
add_library(hil_winch_supervisor speed/winch_supervisor.cpp)
target_include_directories(hil_winch_supervisor PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_winch_supervisor PUBLIC hil_params)

# Layer 3 for one winch as the node and the in-process loop step it: filter, law, guards.
add_library(hil_winch_speed_loop speed/winch_speed_loop.cpp)
target_link_libraries(hil_winch_speed_loop PUBLIC hil_speed_control hil_winch_units)

add_library(hil_sync_control sync/relative_coupling.cpp)
target_include_directories(hil_sync_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_sync_control PUBLIC hil_params)

add_library(hil_dive_planner dive/dive_planner.cpp)
target_link_libraries(hil_dive_planner PUBLIC hil_kinematics)

# Plausibility checks and voting over layer 1's depth meters and inclinometer.
add_library(hil_sensor_voter dive/sensor_voter.cpp)
target_link_libraries(hil_sensor_voter PUBLIC hil_kinematics)

# Layers 1 and 2 as hil-master and the in-process loop step them.
add_library(hil_diving_controller dive/diving_controller.cpp)
target_link_libraries(hil_diving_controller PUBLIC hil_dive_planner hil_sync_control)

add_library(hil_mission mission/mission_manager.cpp)
target_link_libraries(hil_mission PUBLIC hil_dive_planner)

# The node shells (hil-master, hil-speed-controller) wire the laws to DDS, CAN and a clock.
add_subdirectory(node)
