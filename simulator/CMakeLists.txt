# The pure plant model: no clock, no I/O, no allocation in a step.
add_library(hil_winch model/hydraulic_winch.cpp)
target_include_directories(hil_winch PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_winch PUBLIC hil_params)

add_library(hil_world_model model/world.cpp)
target_link_libraries(hil_world_model PUBLIC hil_kinematics hil_params)

add_library(hil_plant model/plant.cpp)
target_link_libraries(hil_plant PUBLIC hil_kinematics hil_winch hil_world_model Eigen3::Eigen)

add_library(hil_sensors model/sensors.cpp)
target_link_libraries(hil_sensors PUBLIC hil_plant)

add_library(hil_winch_test_stand model/winch_test_stand.cpp)
target_link_libraries(hil_winch_test_stand PUBLIC hil_winch)


# What a fault insertion unit does to the plant, its sensors and drives (a scenario's faults).
add_library(hil_fault_injector faults/fault_injector.cpp)
target_link_libraries(hil_fault_injector PUBLIC hil_plant hil_sensors hil_scenario)

add_subdirectory(node)
