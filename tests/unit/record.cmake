# Unit tests of the recording library hil_record (rig/record). Included from tests/CMakeLists.txt.
include(GoogleTest)
if(NOT TARGET GTest::gtest_main)
  find_package(GTest REQUIRED)
endif()

add_executable(record_test ${CMAKE_CURRENT_LIST_DIR}/record_test.cpp)
target_link_libraries(record_test PRIVATE hil_record hil_test_alloc_counter zstd::libzstd_shared ZLIB::ZLIB GTest::gtest_main)
gtest_discover_tests(record_test PROPERTIES LABELS unit)

# McapReader (rig/record/mcap_reader.hpp): round trip with McapWriter, cut and corrupt files.
add_executable(mcap_reader_test ${CMAKE_CURRENT_LIST_DIR}/mcap_reader_test.cpp)
target_link_libraries(mcap_reader_test PRIVATE hil_record zstd::libzstd_shared PkgConfig::LZ4 ZLIB::ZLIB GTest::gtest_main)
gtest_discover_tests(mcap_reader_test PROPERTIES LABELS unit)

# TopicRecorder (rig/record/topic_recorder.hpp): the CDR channels of the rig's topics.
add_executable(topic_recorder_test ${CMAKE_CURRENT_LIST_DIR}/topic_recorder_test.cpp)
target_link_libraries(topic_recorder_test PRIVATE hil_topic_recorder hil_idl_text hil_test_alloc_counter GTest::gtest_main)
gtest_discover_tests(topic_recorder_test PROPERTIES LABELS unit)

# The CAN bus as channels of a recording (rig/record/can_channel.hpp).
add_executable(can_channel_test ${CMAKE_CURRENT_LIST_DIR}/can_channel_test.cpp)
target_link_libraries(can_channel_test PRIVATE hil_can_channel hil_dds_cdr hil_can_frames_idl GTest::gtest_main)
gtest_discover_tests(can_channel_test PROPERTIES LABELS unit)
