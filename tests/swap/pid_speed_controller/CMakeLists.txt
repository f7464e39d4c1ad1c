# pid-speed-controller: a stand-alone stand-in for the rig's role "speed_controller" (a plain PID
# speed loop per winch and the CANopen master of the drive network). It uses none of the
# project's libraries or headers: only the C types idlc generates from hil.idl, constants
# generated from hil.dbc, Cyclone DDS's C API, the C/C++ standard library and POSIX sockets.
cmake_minimum_required(VERSION 3.16)
project(pid_speed_controller VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

get_filename_component(_hil_root "${CMAKE_CURRENT_SOURCE_DIR}/../../.." ABSOLUTE)
set(HIL_IDL "${_hil_root}/idl/hil.idl" CACHE FILEPATH "the rig's DDS contract (hil.idl)")
set(HIL_DBC "${_hil_root}/interfaces/can/hil.dbc" CACHE FILEPATH "the rig's CAN database (hil.dbc)")
foreach(f HIL_IDL HIL_DBC)
  if(NOT EXISTS "${${f}}")
    message(FATAL_ERROR "${f}: '${${f}}' does not exist")
  endif()
endforeach()

find_package(CycloneDDS REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# The DDS types: hil.h / hil.c in this build folder.
idlc_generate(TARGET pid_hil_idl FILES "${HIL_IDL}" WARNINGS no-implicit-extensibility)

# The CAN ids and scalings: hil_dbc.h, regenerated when hil.dbc or the script changes.
set(_dbc_header "${CMAKE_CURRENT_BINARY_DIR}/hil_dbc.h")
add_custom_command(
  OUTPUT "${_dbc_header}"
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/gen_dbc_header.py" "${HIL_DBC}" "${_dbc_header}"
  DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/gen_dbc_header.py" "${HIL_DBC}"
  COMMENT "Generating hil_dbc.h from ${HIL_DBC}"
  VERBATIM)
add_custom_target(pid_hil_dbc DEPENDS "${_dbc_header}")

add_executable(pid-speed-controller main.cpp "${_dbc_header}")
add_dependencies(pid-speed-controller pid_hil_dbc)
target_include_directories(pid-speed-controller PRIVATE "${CMAKE_CURRENT_BINARY_DIR}")
target_compile_options(pid-speed-controller PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(pid-speed-controller PRIVATE pid_hil_idl CycloneDDS::ddsc)
