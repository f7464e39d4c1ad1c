# The CAN half of the contract between nodes: hil.dbc, its codec, CANopen logic,
# transports (virtual, cannelloni UDP, SocketCAN), a candump logger and a bus-load meter. See
# docs/icd.md (part 2, CAN).
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)

add_library(hil_can_codec STATIC codec.cpp canopen.cpp candump_log.cpp bus_load.cpp lockstep_frames.cpp)
target_include_directories(hil_can_codec PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_can_codec PUBLIC hil_params)
target_compile_features(hil_can_codec PUBLIC cxx_std_20)

add_library(hil_can_bus STATIC bus.cpp bus_socketcan.cpp)
target_link_libraries(hil_can_bus PUBLIC hil_can_codec hil_clock Boost::headers Threads::Threads)

set(HIL_CAN_DBC ${CMAKE_CURRENT_SOURCE_DIR}/hil.dbc CACHE INTERNAL "The drive network DBC")
