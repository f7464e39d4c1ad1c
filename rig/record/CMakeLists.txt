# Recording: an MCAP writer (chunked, zstd, indexed, readable when cut short) and a reader of any
# MCAP file (hil-rig replay; zstd, lz4 or uncompressed chunks);
# the CAN log is interfaces/can/candump_log.hpp's CandumpLogger. It reads no clock: every time is
# an argument.
add_library(hil_record STATIC
  mcap_writer.cpp
  mcap_reader.cpp
)
target_compile_features(hil_record PUBLIC cxx_std_20)
target_include_directories(hil_record PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_record PRIVATE zstd::libzstd_shared PkgConfig::LZ4 ZLIB::ZLIB)

# The rig's DDS topics as CDR channels of one MCAP file, idl/hil.idl their schema.
add_library(hil_topic_recorder STATIC topic_recorder.cpp)
target_link_libraries(hil_topic_recorder PUBLIC hil_record hil_dds_cdr PRIVATE hil_idl_text)

# The CAN bus as channels of a recording (can/<bus>, idl/can_frames.idl), from candump logs.
add_library(hil_can_channel STATIC can_channel.cpp)
target_link_libraries(hil_can_channel PUBLIC hil_record hil_can_codec PRIVATE hil_dds_cdr hil_can_frames_idl hil_idl_text)
