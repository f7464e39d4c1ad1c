# Unit tests of the CAN network (interfaces/can). Included from tests/CMakeLists.txt.
if(NOT TARGET hil_can_bus)
  return()
endif()
include(GoogleTest)
set(_can_dir ${CMAKE_CURRENT_LIST_DIR})

# The DBC checks need Debian's python3 (python3-canmatrix, python3-can live in its dist-packages,
# not in a pyenv interpreter that may come first on PATH).
find_program(HIL_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT HIL_SYSTEM_PYTHON3)
  find_program(HIL_SYSTEM_PYTHON3 python3)
endif()

add_executable(can_dbc_tool ${_can_dir}/can_dbc_tool.cpp)
target_link_libraries(can_dbc_tool PRIVATE hil_can_codec hil_can_bus)

set(_can_work ${CMAKE_CURRENT_BINARY_DIR}/can_work)
file(MAKE_DIRECTORY ${_can_work})
if(HIL_SYSTEM_PYTHON3)
  execute_process(COMMAND ${HIL_SYSTEM_PYTHON3} -c "import canmatrix.formats, can"
                  RESULT_VARIABLE _can_py_rc OUTPUT_QUIET ERROR_QUIET)
endif()
if(HIL_SYSTEM_PYTHON3 AND _can_py_rc EQUAL 0)
  add_test(NAME can_dbc_matches_codec
           COMMAND ${HIL_SYSTEM_PYTHON3} ${_can_dir}/can_dbc_check.py ${HIL_CAN_DBC}
                   $<TARGET_FILE:can_dbc_tool> ${_can_work})
  add_test(NAME can_log_read_by_python_can
           COMMAND ${HIL_SYSTEM_PYTHON3} ${_can_dir}/can_log_check.py
                   $<TARGET_FILE:can_dbc_tool> ${_can_work})
  set_tests_properties(can_dbc_matches_codec can_log_read_by_python_can PROPERTIES LABELS unit)
else()
  message(WARNING "python3 with canmatrix and python-can not found (apt-get install "
                  "python3-canmatrix python3-can): the DBC and log cross-checks are not added")
endif()

add_executable(can_codec_test ${_can_dir}/can_codec_test.cpp)
target_link_libraries(can_codec_test PRIVATE hil_can_codec GTest::gtest_main)
gtest_discover_tests(can_codec_test PROPERTIES LABELS unit)

add_executable(can_bus_load_test ${_can_dir}/can_bus_load_test.cpp)
target_link_libraries(can_bus_load_test PRIVATE hil_can_codec hil_test_alloc_counter GTest::gtest_main)
gtest_discover_tests(can_bus_load_test PROPERTIES LABELS unit)

add_executable(can_canopen_test ${_can_dir}/can_canopen_test.cpp)
target_link_libraries(can_canopen_test PRIVATE hil_can_codec GTest::gtest_main)
gtest_discover_tests(can_canopen_test PROPERTIES LABELS unit)

add_executable(can_lockstep_frames_test ${_can_dir}/can_lockstep_frames_test.cpp)
target_link_libraries(can_lockstep_frames_test PRIVATE hil_can_codec GTest::gtest_main)
gtest_discover_tests(can_lockstep_frames_test PROPERTIES LABELS unit)

add_executable(can_bus_test ${_can_dir}/can_bus_test.cpp)
target_link_libraries(can_bus_test PRIVATE hil_can_bus GTest::gtest_main)
gtest_discover_tests(can_bus_test PROPERTIES LABELS unit)

add_executable(can_alloc_test ${_can_dir}/can_alloc_test.cpp)
target_link_libraries(can_alloc_test PRIVATE hil_can_bus hil_test_alloc_counter GTest::gtest_main)
gtest_discover_tests(can_alloc_test PROPERTIES LABELS unit)

# Run by the VM stage inside a guest with vcan0 (docs/icd.md (part 2, CAN)); not registered with ctest.
add_executable(can_socketcan_test ${_can_dir}/can_socketcan_test.cpp)
target_link_libraries(can_socketcan_test PRIVATE hil_can_bus GTest::gtest_main)

if(HIL_BUILD_BENCHMARKS)
  add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/../bench/can ${CMAKE_CURRENT_BINARY_DIR}/bench/can)
endif()
