# Unit tests of the DDS layer: interfaces/dds over Cyclone DDS, on loopback.
# Each test process leases its DDS domain ids (interfaces/dds/domain_lease.hpp, through
# tests/unit/test_domain.hpp), so that ctest -j, and several build trees at once, never share one.
if(TARGET hil_dds)
  foreach(t dds_pubsub_test dds_validate_test dds_config_test dds_alloc_test)
    add_executable(${t} ${CMAKE_CURRENT_LIST_DIR}/${t}.cpp)
    target_link_libraries(${t} PRIVATE hil_dds hil_domain_lease GTest::gtest_main)
    if(t STREQUAL dds_alloc_test)
      target_link_libraries(${t} PRIVATE hil_test_alloc_counter)
    endif()
    gtest_discover_tests(${t} PROPERTIES LABELS unit TIMEOUT 60 DISCOVERY_TIMEOUT 30)
  endforeach()
  add_executable(dds_domain_lease_test ${CMAKE_CURRENT_LIST_DIR}/dds_domain_lease_test.cpp)
  target_link_libraries(dds_domain_lease_test PRIVATE hil_domain_lease GTest::gtest_main)
  gtest_discover_tests(dds_domain_lease_test PROPERTIES LABELS unit)
  add_executable(dds_json_test ${CMAKE_CURRENT_LIST_DIR}/dds_json_test.cpp)
  target_link_libraries(dds_json_test PRIVATE hil_dds_json hil_test_alloc_counter GTest::gtest_main)
  gtest_discover_tests(dds_json_test PROPERTIES LABELS unit)
  if(HIL_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_LIST_DIR}/../bench/dds/CMakeLists.txt)
    add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/../bench/dds ${CMAKE_CURRENT_BINARY_DIR}/bench/dds)
  endif()
endif()

# The writer thread (interfaces/dds/writer_thread.hpp), with a per-thread malloc counter.
if(TARGET hil_dds_writer_thread)
  add_library(hil_test_malloc_counter OBJECT ${CMAKE_CURRENT_LIST_DIR}/malloc_counter.cpp)
  target_include_directories(hil_test_malloc_counter PUBLIC ${PROJECT_SOURCE_DIR})
  add_executable(dds_writer_thread_test ${CMAKE_CURRENT_LIST_DIR}/dds_writer_thread_test.cpp)
  target_link_libraries(dds_writer_thread_test PRIVATE hil_dds_writer_thread hil_domain_lease hil_test_malloc_counter
                        GTest::gtest_main)
  gtest_discover_tests(dds_writer_thread_test PROPERTIES LABELS unit TIMEOUT 60 DISCOVERY_TIMEOUT 30)
endif()

# The reader thread (interfaces/dds/reader_thread.hpp), with the same malloc counter.
if(TARGET hil_dds_reader_thread)
  add_executable(dds_reader_thread_test ${CMAKE_CURRENT_LIST_DIR}/dds_reader_thread_test.cpp)
  target_link_libraries(dds_reader_thread_test PRIVATE hil_dds_reader_thread hil_domain_lease hil_test_malloc_counter
                        GTest::gtest_main)
  gtest_discover_tests(dds_reader_thread_test PROPERTIES LABELS unit TIMEOUT 60 DISCOVERY_TIMEOUT 30)
endif()

# CDR as the wire carries it (interfaces/dds/cdr.hpp).
add_executable(dds_cdr_test ${CMAKE_CURRENT_LIST_DIR}/dds_cdr_test.cpp)
target_link_libraries(dds_cdr_test PRIVATE hil_dds_cdr hil_domain_lease hil_test_alloc_counter GTest::gtest_main)
target_include_directories(dds_cdr_test PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(dds_cdr_test PROPERTIES LABELS unit)

# DDS Security: the identities' permissions, the secured profile, the PKI (openssl) and its checks.
if(TARGET hil_pki)
  add_executable(dds_security_test ${CMAKE_CURRENT_LIST_DIR}/dds_security_test.cpp)
  target_link_libraries(dds_security_test PRIVATE hil_pki hil_dds_security hil_dds GTest::gtest_main)
  gtest_discover_tests(dds_security_test PROPERTIES LABELS unit TIMEOUT 60)
endif()
