# Interop with a second, independent DDS implementation: a Fast DDS 2.9 peer built
# by fastddsgen from the same idl/hil.idl (no -typeobject: Cyclone 0.10 ignores readers that
# send TYPE_INFORMATION). Label `interop`; each test on a leased domain, loopback only.
find_package(fastcdr QUIET)
find_package(fastrtps QUIET)
find_program(HIL_FASTDDSGEN fastddsgen)
if(TARGET hil_dds AND fastcdr_FOUND AND fastrtps_FOUND AND HIL_FASTDDSGEN)
  set(_gen ${CMAKE_CURRENT_BINARY_DIR}/interop/fastdds_gen)
  set(_gen_files ${_gen}/hil.cxx ${_gen}/hil.h ${_gen}/hilPubSubTypes.cxx ${_gen}/hilPubSubTypes.h)
  add_custom_command(
    OUTPUT ${_gen_files}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}
    COMMAND ${HIL_FASTDDSGEN} -replace -d ${_gen} ${PROJECT_SOURCE_DIR}/idl/hil.idl
    DEPENDS ${PROJECT_SOURCE_DIR}/idl/hil.idl
    COMMENT "fastddsgen idl/hil.idl (the Fast DDS interop peer's types)"
    VERBATIM)
  add_executable(hil_fastdds_peer ${CMAKE_CURRENT_LIST_DIR}/fastdds_peer.cpp
                 ${_gen}/hil.cxx ${_gen}/hilPubSubTypes.cxx)
  # Generated code: not ours to warn about.
  set_source_files_properties(${_gen}/hil.cxx ${_gen}/hilPubSubTypes.cxx PROPERTIES COMPILE_OPTIONS -w)
  target_include_directories(hil_fastdds_peer PRIVATE ${_gen} ${PROJECT_SOURCE_DIR})
  target_link_libraries(hil_fastdds_peer PRIVATE fastrtps fastcdr)
  # Never sanitized: libfastrtps 2.9.1 itself trips ASan (new-delete-type-mismatch in
  # ~RTPSReader of its statistics reader) when the peer deletes its entities.
  if(HIL_SANITIZE)
    target_compile_options(hil_fastdds_peer PRIVATE -fno-sanitize=all)
    target_link_options(hil_fastdds_peer PRIVATE -fno-sanitize=all)
  endif()

  add_executable(dds_interop_test ${CMAKE_CURRENT_LIST_DIR}/interop_test.cpp)
  target_link_libraries(dds_interop_test PRIVATE hil_dds hil_domain_lease GTest::gtest_main)
  target_compile_definitions(dds_interop_test PRIVATE
                             HIL_FASTDDS_PEER="$<TARGET_FILE:hil_fastdds_peer>")
  add_dependencies(dds_interop_test hil_fastdds_peer)
  gtest_discover_tests(dds_interop_test PROPERTIES LABELS interop TIMEOUT 60 DISCOVERY_TIMEOUT 30)
else()
  message(STATUS "DDS interop tests off: need hil_dds, fastcdr, fastrtps and fastddsgen")
endif()
