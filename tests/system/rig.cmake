# The distributed rig end to end (label system). Included from tests/CMakeLists.txt.
#   rig_default_run, rig_default_run_again  the default scenario in lockstep, every node a
#                                           process (fixture rig_default)
#   rig_acceptance_test                     the runs pass and agree (tests/system/rig_acceptance_test.cpp)
#   rig_kill_speed_controller[_lockstep]    a node dies mid-run (rig_kill.sh)
#   rig_interrupt                           SIGINT and SIGKILL of hil-rig leave no process
#   rig_test_folder                         hil-rig test: two scenarios at once, aggregate JUnit (rig_test_folder.sh)
#   rig_test_select                         hil-rig test's filters, tags, expected failures, fail-fast,
#                                           timeouts and shards, hil-rig merge, the JUnit schema (rig_test_select.sh)
#   rt_commands_follow_feedback             real time: the valve commands answer their own SYNC's
#                                           feedback (rt_commands_follow_feedback.sh)
#   rig_bad_*, node_*                       bad input: exit code 2, one line naming what is wrong
set(HIL_RIG_RUNS ${CMAKE_BINARY_DIR}/rig-runs)
add_test(NAME rig_runs_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${HIL_RIG_RUNS})
set_tests_properties(rig_runs_clean PROPERTIES LABELS system FIXTURES_SETUP rig_clean)
add_test(NAME rig_default_run COMMAND hil-rig run --out ${HIL_RIG_RUNS}/default-1 --no-progress)
add_test(NAME rig_default_run_again COMMAND hil-rig run --out ${HIL_RIG_RUNS}/default-2 --no-progress)
set_tests_properties(rig_default_run rig_default_run_again PROPERTIES LABELS system TIMEOUT 600 RUN_SERIAL TRUE
                     FIXTURES_SETUP rig_default FIXTURES_REQUIRED rig_clean)

# The same default dive in one process (hil-rig dive: the control libraries stepped by
# rig/scenario/closed_loop), for RigDefaultScenario.TheFullRigAndTheInProcessLoopAgree.
add_test(NAME rig_dive_default COMMAND hil-rig dive --json ${HIL_RIG_RUNS}/dive-default/dive.json)
add_test(NAME rig_dive_ideal COMMAND hil-rig dive --world ideal --json ${HIL_RIG_RUNS}/dive-ideal/dive.json)
set_tests_properties(rig_dive_default rig_dive_ideal PROPERTIES LABELS system FIXTURES_SETUP rig_default
                     FIXTURES_REQUIRED rig_clean)
# The default dive in the ideal world on the full rig, for the same comparison without noise.
add_test(NAME rig_default_ideal COMMAND hil-rig run ${CMAKE_CURRENT_SOURCE_DIR}/system/scenarios/default_ideal.yaml
                                        --out ${HIL_RIG_RUNS}/default-ideal --no-progress)
set_tests_properties(rig_default_ideal PROPERTIES LABELS system TIMEOUT 600 FIXTURES_SETUP rig_default
                     FIXTURES_REQUIRED rig_clean)

# Model mismatch on the full rig: the controllers keep params.yaml's platform, the simulator's
# plant has anchor 1 0.5 m off and 5 % more net buoyancy (scenarios/model_mismatch.yaml).
add_test(NAME rig_model_mismatch COMMAND hil-rig run ${CMAKE_CURRENT_SOURCE_DIR}/system/scenarios/model_mismatch.yaml
                                         --out ${HIL_RIG_RUNS}/model-mismatch --no-progress)
set_tests_properties(rig_model_mismatch PROPERTIES LABELS system TIMEOUT 300 FIXTURES_SETUP rig_default
                     FIXTURES_REQUIRED rig_clean)

add_executable(rig_acceptance_test system/rig_acceptance_test.cpp)
target_link_libraries(rig_acceptance_test PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
gtest_discover_tests(rig_acceptance_test
  PROPERTIES FIXTURES_REQUIRED rig_default LABELS system ENVIRONMENT "HIL_RIG_RUNS=${HIL_RIG_RUNS}")

# What a run leaves for people and other tools (rig_report_test.cpp): a 3 s lockstep run's can.log
# read by Debian's log2asc, and the report of a 150 s lockstep run with a fault (figures, header,
# a chromium screenshot kept as rig-runs/report-fault/screenshot.png).
add_test(NAME rig_can_log_run COMMAND hil-rig run ${CMAKE_CURRENT_SOURCE_DIR}/system/scenarios/can_log_short.yaml
                                      --out ${HIL_RIG_RUNS}/can-log-short --no-progress)
add_test(NAME rig_report_run COMMAND hil-rig run ${CMAKE_CURRENT_SOURCE_DIR}/system/scenarios/report_fault.yaml
                                     --out ${HIL_RIG_RUNS}/report-fault --no-progress)
set_tests_properties(rig_can_log_run rig_report_run PROPERTIES LABELS system TIMEOUT 300 FIXTURES_SETUP rig_report
                     FIXTURES_REQUIRED rig_clean)
add_executable(rig_report_test system/rig_report_test.cpp)
target_link_libraries(rig_report_test PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json hil_build_info)
gtest_discover_tests(rig_report_test TEST_PREFIX rig_report.
  PROPERTIES FIXTURES_REQUIRED rig_report LABELS system TIMEOUT 120 ENVIRONMENT "HIL_RIG_RUNS=${HIL_RIG_RUNS}")

set(HIL_SHORT_DIVE ${CMAKE_CURRENT_SOURCE_DIR}/system/scenarios/short_dive.yaml)
add_test(NAME rig_kill_speed_controller
         COMMAND ${HIL_LEASE} bash ${CMAKE_CURRENT_SOURCE_DIR}/system/rig_kill.sh $<TARGET_FILE:hil-rig> ${HIL_SHORT_DIVE}
                 ${HIL_RIG_RUNS}/kill-realtime realtime {domain})
add_test(NAME rig_kill_speed_controller_lockstep
         COMMAND ${HIL_LEASE} bash ${CMAKE_CURRENT_SOURCE_DIR}/system/rig_kill.sh $<TARGET_FILE:hil-rig> ${HIL_SHORT_DIVE}
                 ${HIL_RIG_RUNS}/kill-lockstep lockstep {domain})
add_test(NAME rig_interrupt
         COMMAND ${HIL_LEASE} --count 2 bash ${CMAKE_CURRENT_SOURCE_DIR}/system/rig_interrupt.sh $<TARGET_FILE:hil-rig>
                 ${HIL_SHORT_DIVE} ${HIL_RIG_RUNS}/interrupt {domain})
set_tests_properties(rig_kill_speed_controller rig_kill_speed_controller_lockstep rig_interrupt PROPERTIES
                     LABELS system TIMEOUT 180 RUN_SERIAL TRUE FIXTURES_REQUIRED rig_clean)
# hil-rig test: a folder of two scenarios at once, one failing; the aggregate reports.
add_test(NAME rig_test_folder
         COMMAND ${HIL_LEASE} --count 4 bash ${CMAKE_CURRENT_SOURCE_DIR}/system/rig_test_folder.sh $<TARGET_FILE:hil-rig>
                 ${HIL_RIG_RUNS}/test-folder {domain})
set_tests_properties(rig_test_folder PROPERTIES LABELS system TIMEOUT 180 RUN_SERIAL TRUE FIXTURES_REQUIRED rig_clean)
# hil-rig test's selection and expectations, shards merged, every JUnit file against the schema.
add_test(NAME rig_test_select
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/rig_test_select.sh $<TARGET_FILE:hil-rig>
                 ${CMAKE_CURRENT_SOURCE_DIR}/system/junit.xsd ${HIL_RIG_RUNS}/test-select)
set_tests_properties(rig_test_select PROPERTIES LABELS system TIMEOUT 400 RUN_SERIAL TRUE FIXTURES_REQUIRED rig_clean)
# The fault library in lockstep, every scenario with its expected reactions, and two runs of a
# faulty scenario byte-identical (two leased domains: a DDS fault's plant takes the second).
add_test(NAME rig_faults
         COMMAND ${HIL_LEASE} --count 2 bash ${CMAKE_CURRENT_SOURCE_DIR}/system/rig_faults.sh $<TARGET_FILE:hil-rig>
                 ${PROJECT_SOURCE_DIR}/rig/scenarios/faults ${HIL_RIG_RUNS}/faults {domain})
set_tests_properties(rig_faults PROPERTIES LABELS system TIMEOUT 1200 RUN_SERIAL TRUE FIXTURES_REQUIRED rig_clean)
# The real-time selection (rig/scenarios/faults/realtime): node faults (a killed, hung and
# restarted controller node) and real-time copies of library scenarios, one at a time (RUN_SERIAL:
# their reaction times are wall time).
add_test(NAME rig_faults_realtime
         COMMAND hil-rig test ${PROJECT_SOURCE_DIR}/rig/scenarios/faults/realtime --out ${HIL_RIG_RUNS}/faults-realtime
                 --jobs 1)
set_tests_properties(rig_faults_realtime PROPERTIES LABELS system TIMEOUT 600 RUN_SERIAL TRUE FIXTURES_REQUIRED rig_clean)
# Real time (rt_bench for 10 s, domain 222): the speed controller does not fall a cycle behind.
add_test(NAME rt_commands_follow_feedback
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/rt_commands_follow_feedback.sh ${CMAKE_BINARY_DIR}
                 ${HIL_RIG_RUNS}/rt-feedback)
set_tests_properties(rt_commands_follow_feedback PROPERTIES LABELS system TIMEOUT 120 RUN_SERIAL TRUE
                     FIXTURES_REQUIRED rig_clean)

# Bad input to hil-rig run and to the nodes.
set(BADRIG ${CMAKE_CURRENT_BINARY_DIR}/bad_rig)
file(MAKE_DIRECTORY ${BADRIG})
file(READ ${PROJECT_SOURCE_DIR}/rig/scenarios/default.yaml HIL_DEFAULT_SCENARIO)
string(REPLACE "target_depth_m: 40.0" "target_depth_m: 140.0" deep "${HIL_DEFAULT_SCENARIO}")
file(WRITE ${BADRIG}/too_deep.yaml "${deep}")
string(REPLACE "seed: 1" "seed: 1\nfaults: [{winch: T1, kind: stuck}]" faults "${HIL_DEFAULT_SCENARIO}")
file(WRITE ${BADRIG}/faults.yaml "${faults}")
string(REPLACE "duration_s:" "duraton_s: 10\nduration_s:" typo "${HIL_DEFAULT_SCENARIO}")
file(WRITE ${BADRIG}/typo.yaml "${typo}")
file(READ ${PROJECT_SOURCE_DIR}/rig/rig.yaml HIL_RIG_YAML)
string(REPLACE "exec: hil-master" "exec: no-such-master" noexec "${HIL_RIG_YAML}")
file(WRITE ${BADRIG}/no_exec.yaml "${noexec}")
string(REPLACE "  monitor:" "  recorder:\n    exec: hil-monitor\n  monitor:" role "${HIL_RIG_YAML}")
file(WRITE ${BADRIG}/unknown_role.yaml "${role}")
# A master that never reports its health: the run must name it.
string(REPLACE "exec: hil-master\n    args: [--name, \"{name}\", --mode, \"{mode}\", --domain, \"{domain}\", --dds-profile, \"{dds_profile}\"]"
               "exec: /bin/sleep\n    args: [\"120\"]" silent "${HIL_RIG_YAML}")
string(REPLACE "ready_timeout_s: 30" "ready_timeout_s: 3" silent "${silent}")
file(WRITE ${BADRIG}/silent_master.yaml "${silent}")
hil_bad_input(rig_bad_scenario_range "too_deep.yaml;mission\\[0\\].target_depth_m;140.0;expected a depth in \\[1, 100\\] m"
              ${HIL_RIG} run ${BADRIG}/too_deep.yaml --out ${BADRIG}/out)
# A --domain-base whose last scenario would get a domain past Cyclone's 232.
hil_bad_input(rig_bad_domain_base "--domain-base: 231 with;expected a base of at most"
              ${HIL_RIG} test ${PROJECT_SOURCE_DIR}/rig/scenarios --domain-base 231 --out ${BADRIG}/out-domain-base)
hil_bad_input(rig_bad_scenario_faults "faults.yaml;key 'faults\\[0\\].kind';value 'stuck' is not a fault kind;expected one of sensor_bias" ${HIL_RIG} run ${BADRIG}/faults.yaml --out ${BADRIG}/out)
hil_bad_input(rig_faultbox_one_bus "--can;socketcan://vcan0;one bus;hil-faultbox" ${HIL_RIG} run
              ${PROJECT_SOURCE_DIR}/rig/scenarios/faults/can_hold.yaml --can socketcan://vcan0 --out ${BADRIG}/out)
hil_bad_input(rig_node_fault_lockstep "faults\\[0\\];node_kill;needs real time" ${HIL_RIG} run
              ${PROJECT_SOURCE_DIR}/rig/scenarios/faults/realtime/node_kill.yaml --mode lockstep --out ${BADRIG}/out)
hil_bad_input(rig_bad_scenario_unknown_key "typo.yaml;duraton_s;unknown key" ${HIL_RIG} run ${BADRIG}/typo.yaml --out ${BADRIG}/out)
hil_bad_input(rig_bad_exec "no_exec.yaml;roles.master.exec;no-such-master;expected" ${HIL_RIG} run --rig ${BADRIG}/no_exec.yaml --out ${BADRIG}/out)
hil_bad_input(rig_bad_role "unknown_role.yaml;roles.recorder;unknown key" ${HIL_RIG} run --rig ${BADRIG}/unknown_role.yaml --out ${BADRIG}/out)
hil_bad_input(rig_bad_mode "--mode;fast" ${HIL_RIG} run --mode fast)
hil_bad_input(rig_bad_cpu_slot "--cpu-slot;2000;not in range 0 to 1023" ${HIL_RIG} run --cpu-slot 2000)
add_test(NAME rig_node_never_ready COMMAND ${CMAKE_COMMAND}
         "-DCMD=${HIL_RIG};run;--rig;${BADRIG}/silent_master.yaml;--out;${BADRIG}/silent;--no-progress"
         -DCODE=1 "-DMATCH=not ready after 3 s: hil-master \\(master\\) never reported its health"
         -P ${CMAKE_CURRENT_SOURCE_DIR}/system/expect_exit.cmake)
set_tests_properties(rig_node_never_ready PROPERTIES LABELS system TIMEOUT 60 RUN_SERIAL TRUE)
foreach(node hil-simulator hil-master hil-speed-controller hil-monitor hil-faultbox)
  add_test(NAME node_help_${node} COMMAND ${node} --help)
  set_tests_properties(node_help_${node} PROPERTIES LABELS system PASS_REGULAR_EXPRESSION "--config")
  # The choices are listed as {a, b}: no CLI11 transformer text.
  add_test(NAME node_help_choices_${node} COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:${node}>;--help" -DCODE=0
           "-DMATCH=--mode TEXT:{realtime, lockstep}=realtime;--log-level TEXT:{trace, debug, info, warn, error}"
           "-DNOMATCH=->;ENUM; OR {" -P ${CMAKE_CURRENT_SOURCE_DIR}/system/expect_stdout.cmake)
  set_tests_properties(node_help_choices_${node} PROPERTIES LABELS system)
endforeach()
# Every binary answers --version with "<binary> <version> (<commit>)" and exits 0.
foreach(node hil-simulator hil-master hil-speed-controller hil-monitor hil-faultbox hil-rig)
  add_test(NAME node_version_${node} COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:${node}>;--version" -DCODE=0
           "-DMATCH=^${node} ${PROJECT_VERSION} \\(([0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f](-dirty)?|unknown)\\)$"
           -P ${CMAKE_CURRENT_SOURCE_DIR}/system/expect_stdout.cmake)
  set_tests_properties(node_version_${node} PROPERTIES LABELS system)
endforeach()
hil_bad_input(node_bad_domain_hil-simulator "--domain;500" $<TARGET_FILE:hil-simulator> --domain 500 --can udp://1@127.0.0.1:2)
hil_bad_input(node_bad_domain_hil-speed-controller "--domain;500" $<TARGET_FILE:hil-speed-controller> --domain 500 --can udp://1@127.0.0.1:2)
hil_bad_input(node_bad_domain_hil-master "--domain;500" $<TARGET_FILE:hil-master> --domain 500)
hil_bad_input(node_bad_domain_hil-monitor "--domain;500" $<TARGET_FILE:hil-monitor> --domain 500)
hil_bad_input(node_bad_can_uri "--can;tcp://x;expected" $<TARGET_FILE:hil-simulator> --can tcp://x)
hil_bad_input(node_bad_domain_hil-faultbox "--domain;500" $<TARGET_FILE:hil-faultbox> --domain 500
              --cabinet udp://1@127.0.0.1:2 --plant udp://3@127.0.0.1:4)
hil_bad_input(faultbox_bad_link "--plant;tcp://x;expected" $<TARGET_FILE:hil-faultbox> --cabinet udp://1@127.0.0.1:2
              --plant tcp://x)
hil_bad_input(node_bad_params "--params;/nonexistent" $<TARGET_FILE:hil-master> --params /nonexistent)
