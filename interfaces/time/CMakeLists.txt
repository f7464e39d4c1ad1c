# The one clock interface: monotonic, wall, simulated and lockstep-step time, absolute-deadline
# periods, I/O deadlines and stopwatches.
add_library(hil_clock clock.cpp loop_stats.cpp deadline.cpp step_clock.cpp)
target_include_directories(hil_clock PUBLIC ${PROJECT_SOURCE_DIR})
