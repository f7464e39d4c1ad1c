# The platform's geometry (the paper's (1)-(10)) and the winch's unit conversions: what the
# controller and the plant both need, owned by neither. Pure functions of the parameters.
add_library(hil_kinematics kinematics.cpp)
target_include_directories(hil_kinematics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_kinematics PUBLIC hil_params)

add_library(hil_winch_units winch_units.cpp)
target_include_directories(hil_winch_units PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_winch_units PUBLIC hil_params)
