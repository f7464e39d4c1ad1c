# Recording: an MCAP writer (unchunked, readable when cut short) and its reader (hil-rig replay);
# the CAN log is interfaces/can/candump_log.hpp's CandumpLogger. It reads no clock: every time is
# an argument.
add_library(hil_record STATIC
  mcap_writer.cpp
  mcap_reader.cpp
)
target_compile_features(hil_record PUBLIC cxx_std_20)
target_include_directories(hil_record PUBLIC ${PROJECT_SOURCE_DIR})

# The rig's DDS topics as JSON channels of one MCAP file.
add_library(hil_topic_recorder STATIC topic_recorder.cpp)
target_link_libraries(hil_topic_recorder PUBLIC hil_record hil_dds_json)
