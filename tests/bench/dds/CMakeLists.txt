# DDS latency benchmark: the typed layer's ping-pong against ddsperf, same run.
# Added from tests/unit/dds.cmake when HIL_BUILD_BENCHMARKS is on.
add_executable(dds_pingpong dds_pingpong.cpp)
target_link_libraries(dds_pingpong PRIVATE hil_dds)
