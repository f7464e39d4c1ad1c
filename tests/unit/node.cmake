# Unit tests of the distributed rig's pure parts and shells, label `unit`. Every ctest
# name starts with rig_<executable>. so that `ctest -L unit -R rig_` selects exactly these.
#   rig_scenario_test      config/scenario (hil_scenario)
#   rig_mission_test       controller/mission (hil_mission)
#   rig_requirements_test  rig/monitor/requirements (hil_requirements)
#   rig_launch_test        rig/launch: rig_config, junit, process (hil_launch)
#   rig_outcome_test       rig/launch/outcome: outcomes, JUnit suites, selection, shards, fault coverage
#   rig_lockstep_test      interfaces/node/lockstep over DDS on loopback, each test on a leased domain
#   rig_node_options_test  interfaces/node/node: the common options' number checks
#   rig_step_window_test   interfaces/node/step_window (samples by step) and the input ledger
#   rig_write_file_test    interfaces/file/write_file: whole or not at all, failures named
#   file_digest_test       interfaces/file/digest: SHA-256 test vectors, a file read whole
#   rig_verdict_channel_test  rig/monitor/verdict_channel: hil-rig's private verdict pipe
set(HIL_RIG_UNIT_TMP ${CMAKE_CURRENT_BINARY_DIR}/rig_unit_tmp)

add_executable(rig_scenario_test ${CMAKE_CURRENT_LIST_DIR}/rig_scenario_test.cpp)
target_link_libraries(rig_scenario_test PRIVATE hil_scenario GTest::gtest_main)
target_compile_definitions(rig_scenario_test PRIVATE
  HIL_DEFAULT_SCENARIO_PATH="${PROJECT_SOURCE_DIR}/rig/scenarios/default.yaml"
  HIL_DRY_RUN_SCENARIO_PATH="${PROJECT_SOURCE_DIR}/rig/dry_run.yaml"
  HIL_SCENARIO_TEST_DIR="${PROJECT_SOURCE_DIR}/rig/scenarios")
gtest_discover_tests(rig_scenario_test TEST_PREFIX rig_scenario. PROPERTIES LABELS unit)

add_executable(rig_mission_test ${CMAKE_CURRENT_LIST_DIR}/rig_mission_test.cpp)
target_link_libraries(rig_mission_test PRIVATE hil_mission hil_params_loader GTest::gtest_main)
gtest_discover_tests(rig_mission_test TEST_PREFIX rig_mission. PROPERTIES LABELS unit)

add_executable(rig_requirements_test ${CMAKE_CURRENT_LIST_DIR}/rig_requirements_test.cpp)
target_link_libraries(rig_requirements_test PRIVATE hil_requirements hil_params_loader GTest::gtest_main)
gtest_discover_tests(rig_requirements_test TEST_PREFIX rig_requirements. PROPERTIES LABELS unit)

if(TARGET hil_launch)
  add_executable(rig_launch_test ${CMAKE_CURRENT_LIST_DIR}/rig_config_test.cpp
                 ${CMAKE_CURRENT_LIST_DIR}/rig_junit_test.cpp ${CMAKE_CURRENT_LIST_DIR}/rig_process_test.cpp)
  target_link_libraries(rig_launch_test PRIVATE hil_launch GTest::gtest_main)
  target_compile_definitions(rig_launch_test PRIVATE HIL_RIG_UNIT_TMP="${HIL_RIG_UNIT_TMP}"
                             HIL_OPERATING_MD_PATH="${PROJECT_SOURCE_DIR}/docs/operating.md")
  gtest_discover_tests(rig_launch_test TEST_PREFIX rig_launch. PROPERTIES LABELS unit TIMEOUT 60)
  add_executable(rig_outcome_test ${CMAKE_CURRENT_LIST_DIR}/rig_outcome_test.cpp)
  target_link_libraries(rig_outcome_test PRIVATE hil_outcome GTest::gtest_main)
  target_compile_definitions(rig_outcome_test PRIVATE HIL_RIG_UNIT_TMP="${HIL_RIG_UNIT_TMP}")
  gtest_discover_tests(rig_outcome_test TEST_PREFIX rig_outcome. PROPERTIES LABELS unit)
endif()

hil_unit_test(rig_write_file write_file_test.cpp hil_file)
hil_unit_test(file_digest digest_test.cpp hil_digest)
hil_unit_test(rig_verdict_channel verdict_channel_test.cpp hil_verdict_channel)

if(TARGET hil_node)
  hil_unit_test(rig_step_window step_window_test.cpp hil_node)
  hil_unit_test(rig_node_options node_options_test.cpp hil_node)
  # The alarm publisher (on a leased domain) and the health cadence.
  hil_unit_test(rig_node_plumbing node_plumbing_test.cpp hil_node hil_domain_lease)
  add_executable(rig_lockstep_test ${CMAKE_CURRENT_LIST_DIR}/rig_lockstep_test.cpp)
  target_link_libraries(rig_lockstep_test PRIVATE hil_node hil_domain_lease GTest::gtest_main)
  gtest_discover_tests(rig_lockstep_test TEST_PREFIX rig_lockstep. PROPERTIES LABELS unit TIMEOUT 60
                       DISCOVERY_TIMEOUT 30)
endif()
