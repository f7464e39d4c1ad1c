# What every node shell shares: the common command line, signals, logging, the lockstep protocol,
# the CAN receive thread and health publishing.
add_library(hil_alarm STATIC alarm.cpp)
target_link_libraries(hil_alarm PUBLIC hil_dds hil_dds_writer_thread hil_clock spdlog::spdlog)

add_library(hil_node STATIC node.cpp lockstep.cpp can_thread.cpp health.cpp)
target_link_libraries(hil_node PUBLIC hil_alarm hil_dds hil_dds_writer_thread hil_dds_reader_thread hil_can_bus hil_clock hil_params_loader hil_scenario CLI11::CLI11
                      spdlog::spdlog)
