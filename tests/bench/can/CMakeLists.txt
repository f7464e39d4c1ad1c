# Google Benchmark of the CAN codec: encode + decode of a full cycle (SYNC + 8 TPDO1 + 8 RPDO1).
add_executable(can_bench can_bench.cpp)
target_link_libraries(can_bench PRIVATE hil_can_bus benchmark::benchmark)

# What hil-faultbox adds to a frame's path in real time, against a direct UDP link in the same
# run (docs/operating.md, "The fault box"): build/tests/bench/can/faultbox_latency.
add_executable(faultbox_latency faultbox_latency.cpp)
target_link_libraries(faultbox_latency PRIVATE hil_can_bus hil_launch hil_clock CLI11::CLI11 nlohmann_json::nlohmann_json)
add_dependencies(faultbox_latency hil-faultbox)
target_compile_definitions(faultbox_latency PRIVATE HIL_FAULTBOX_PATH="$<TARGET_FILE:hil-faultbox>")
