# The "two hosts" proof: the simulator in one network namespace, the controller nodes and
# hil-rig in another, joined by a veth pair; DDS discovery and the CAN-over-UDP link cross it
# and the default scenario must pass. Needs root and `ip netns` (CI runs as root); without
# them the script exits 77 and ctest reports the test as skipped.
if(TARGET hil-rig)
  find_program(HIL_BASH bash)
  if(HIL_BASH)
    add_test(NAME rig_two_namespaces
             COMMAND ${HIL_BASH} ${CMAKE_CURRENT_LIST_DIR}/netns_test.sh
                     ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/netns-out $<TARGET_FILE:hil-rig>)
    set_tests_properties(rig_two_namespaces PROPERTIES
                         LABELS system TIMEOUT 300 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
  endif()
endif()
