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
