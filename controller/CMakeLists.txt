# The pure control laws: no clock, no I/O, no allocation in a step.
add_library(hil_speed_control speed/winch_model.cpp speed/arbfnn_bsmc.cpp speed/pid_speed.cpp
            speed/reference_filter.cpp)
target_include_directories(hil_speed_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_speed_control PUBLIC hil_params)

add_library(hil_sync_control sync/relative_coupling.cpp)
target_include_directories(hil_sync_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_sync_control PUBLIC hil_params)

add_library(hil_dive_planner dive/dive_planner.cpp)
target_link_libraries(hil_dive_planner PUBLIC hil_kinematics)

add_library(hil_mission mission/mission_manager.cpp)
target_link_libraries(hil_mission PUBLIC hil_dive_planner)

# The node shells (hil-master, hil-speed-controller) wire the laws to DDS, CAN and a clock.
add_subdirectory(node)
