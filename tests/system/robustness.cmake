# Runs that try to get a false verdict, a crash or a deadlock out of the rig (label system).
# Included from tests/CMakeLists.txt after rig.cmake (HIL_RIG_RUNS, the rig_clean fixture). Each test leases its DDS
# domain (HIL_LEASE, tests/CMakeLists.txt), and so its CAN UDP ports.
#   rig_disk_full        --out on a tmpfs that fills: exit 1 naming the files, a valid recording,
#                        no verdict file left; full at start: exit 2 naming the cause
#   rig_forged_verdict   a foreign participant's hil/verdict (passed) does not pass a failing run
#   rig_stale_results    a configuration error or a killed hil-rig leaves no earlier result
add_executable(forge_sample ${CMAKE_CURRENT_LIST_DIR}/forge_sample.cpp)
target_link_libraries(forge_sample PRIVATE hil_dds CLI11::CLI11)
set(HIL_SHORT_LOCKSTEP ${CMAKE_CURRENT_LIST_DIR}/scenarios/short_lockstep.yaml)
add_test(NAME rig_disk_full
         COMMAND ${HIL_LEASE} bash ${CMAKE_CURRENT_LIST_DIR}/rig_disk_full.sh $<TARGET_FILE:hil-rig> ${HIL_SHORT_LOCKSTEP}
                 ${HIL_RIG_RUNS}/disk-full {domain} ${HIL_JS_DIR})
add_test(NAME rig_forged_verdict
         COMMAND ${HIL_LEASE} bash ${CMAKE_CURRENT_LIST_DIR}/rig_forged_verdict.sh $<TARGET_FILE:hil-rig>
                 $<TARGET_FILE:forge_sample> ${HIL_SHORT_LOCKSTEP} ${HIL_RIG_RUNS}/forged-verdict {domain})
add_test(NAME rig_stale_results
         COMMAND ${HIL_LEASE} bash ${CMAKE_CURRENT_LIST_DIR}/rig_stale_results.sh $<TARGET_FILE:hil-rig> ${HIL_SHORT_LOCKSTEP}
                 ${HIL_RIG_RUNS}/stale-results {domain})
set_tests_properties(rig_disk_full rig_forged_verdict rig_stale_results PROPERTIES
                     LABELS system TIMEOUT 300 RUN_SERIAL TRUE FIXTURES_REQUIRED rig_clean)

# Configuration that could deadlock the rig, be taken silently or be mistaken for a run failure:
# each is refused with exit 2 and one line naming the file or flag, the value and what was
# expected. The runs never get as far as starting a node that waits.
set(BADCFG ${CMAKE_CURRENT_BINARY_DIR}/bad_config)
file(MAKE_DIRECTORY ${BADCFG})
# Writes ${BADCFG}/<name>: text with one occurrence of what replaced by with.
function(hil_bad_variant name text what with)
  string(REPLACE "${what}" "${with}" _v "${text}")
  if(_v STREQUAL text)  # the file it varies has changed: the variant would not be bad
    message(FATAL_ERROR "hil_bad_variant(${name}): '${what}' is not in the text it varies")
  endif()
  file(WRITE ${BADCFG}/${name} "${_v}")
endfunction()
file(READ ${PROJECT_SOURCE_DIR}/rig/rig.yaml _rig)
hil_bad_variant(role_twice.yaml "${_rig}" "  monitor:\n" "  master:\n    exec: /bin/false\n  monitor:\n")
hil_bad_variant(same_name.yaml "${_rig}" "  master:\n" "  master:\n    name: hil-simulator\n")
hil_bad_variant(name_path.yaml "${_rig}" "  master:\n" "  master:\n    name: ../../escaped\n")
hil_bad_variant(bad_profile.yaml "${_rig}" "profile: loopback" "profile: no-such-profile")
file(WRITE ${BADCFG}/broken.xml "<CycloneDDS><Domain><General><Nonsense/></General></Domain></CycloneDDS>\n")
hil_bad_variant(broken_profile.yaml "${_rig}" "profile: loopback" "profile: ${BADCFG}/broken.xml")
hil_bad_variant(bad_security.yaml "${_rig}" "profile: loopback" "profile: loopback\n  security: /nonexistent/pki")
hil_bad_variant(not_a_pki.yaml "${_rig}" "profile: loopback" "profile: loopback\n  security: ${BADCFG}")
hil_bad_variant(bad_can.yaml "${_rig}" "can: udp" "can: tcp://somewhere")
hil_bad_variant(bad_args.yaml "${_rig}" "--foxglove-port, \"{foxglove_port}\"]" "--foxglove-port, \"{foxglove_port}\", --node-timeout, nan]")
file(READ ${PROJECT_SOURCE_DIR}/config/params.yaml _params)
string(REGEX REPLACE "sync_period_s: [0-9.]+" "sync_period_s: 0.01" _sync "${_params}")
file(WRITE ${BADCFG}/sync_period.yaml "${_sync}")
string(REGEX REPLACE "speed_period_s: [0-9.]+" "speed_period_s: 0.01" _speed "${_params}")
string(REGEX REPLACE "sync_period_s: [0-9.]+" "sync_period_s: 0.01" _speed "${_speed}")
file(WRITE ${BADCFG}/speed_period.yaml "${_speed}")
file(READ ${HIL_SHORT_LOCKSTEP} _sc)
hil_bad_variant(control_name.yaml "${_sc}" "name: short-lockstep" "name: \"bell\\a and \\e[31mred\"")
hil_bad_variant(nul_name.yaml "${_sc}" "name: short-lockstep" "name: \"nul\\0name\"")
file(WRITE ${BADCFG}/a_file "not a folder\n")
set(_opts --no-progress --out ${BADCFG}/out)
set(_run ${HIL_RIG} run ${HIL_SHORT_LOCKSTEP} ${_opts})
hil_bad_input(rig_bad_role_twice "role_twice.yaml;roles.master;is given twice;each key once" ${_run} --rig ${BADCFG}/role_twice.yaml)
hil_bad_input(rig_bad_same_name "same_name.yaml;roles.master.name;hil-simulator;is the name of roles.simulator too"
              ${_run} --rig ${BADCFG}/same_name.yaml)
hil_bad_input(rig_bad_name_path "name_path.yaml;roles.master.name;../../escaped;is not a node name"
              ${_run} --rig ${BADCFG}/name_path.yaml)
hil_bad_input(rig_bad_dds_profile "bad_profile.yaml;dds.profile;no-such-profile" ${_run} --rig ${BADCFG}/bad_profile.yaml)
hil_bad_input(rig_bad_dds_security "bad_security.yaml;dds.security;/nonexistent/pki;is not a directory"
              ${_run} --rig ${BADCFG}/bad_security.yaml)
hil_bad_input(rig_bad_dds_security_dir "not_a_pki.yaml;dds.security;not a PKI directory made by hil-rig pki init"
              ${_run} --rig ${BADCFG}/not_a_pki.yaml)
# hil-rig pki's bad input: exit 2, one line naming what is wrong, before openssl runs.
hil_bad_input(pki_init_not_empty "pki init;${BADCFG};is not empty" ${HIL_RIG} pki init ${BADCFG})
hil_bad_input(pki_init_bad_domains "--domains;0-300;expected MIN-MAX" ${HIL_RIG} pki init ${BADCFG}/new-pki --domains 0-300)
hil_bad_input(pki_issue_bad_role "--role;intruder" ${HIL_RIG} pki issue ${BADCFG} cabinet --role intruder)
hil_bad_input(pki_issue_not_a_pki "not a PKI directory" ${HIL_RIG} pki issue ${BADCFG} cabinet --role master)
hil_bad_input(rig_bad_dds_profile_xml "broken_profile.yaml;dds.profile;does not start a DDS participant"
              ${_run} --rig ${BADCFG}/broken_profile.yaml)
hil_bad_input(rig_bad_can_in_rig_file "bad_can.yaml;key 'can';tcp://somewhere;unknown scheme" ${_run} --rig ${BADCFG}/bad_can.yaml)
hil_bad_input(rig_bad_can_flag "--can;'tcp://x';unknown scheme" ${_run} --can tcp://x)
hil_bad_input(rig_bad_can_virtual "--can;'virtual://x';in-process bus;expected udp://" ${_run} --can virtual://x)
# The one of these that starts nodes: an --out of its own, so that the others, clearing theirs
# at the same time under ctest -j, cannot empty the log it quotes.
hil_bad_input(rig_bad_role_args "hil-monitor \\(role monitor\\) refused its configuration;--node-timeout;nan"
              ${HIL_RIG} run ${HIL_SHORT_LOCKSTEP} --no-progress --out ${BADCFG}/out-role-args
              --rig ${BADCFG}/bad_args.yaml)
hil_bad_input(rig_bad_sync_period "sync_period.yaml;rates.sync_period_s;0.01;differs from rates.speed_period_s"
              ${_run} --params ${BADCFG}/sync_period.yaml)
hil_bad_input(rig_bad_speed_period "speed_period.yaml;rates.speed_period_s;0.01;SYNC period"
              ${_run} --params ${BADCFG}/speed_period.yaml)
hil_bad_input(rig_bad_drain_nan "--drain;'nan';expected seconds in \\[0, 60\\]" ${_run} --drain nan)
hil_bad_input(rig_bad_out_file "--out;a_file;is not a folder" ${HIL_RIG} run ${HIL_SHORT_LOCKSTEP} --out ${BADCFG}/a_file)
hil_bad_input(rig_bad_scenario_control "control_name.yaml;key 'name';is not printable text" ${HIL_RIG} run ${BADCFG}/control_name.yaml ${_opts})
hil_bad_input(rig_bad_scenario_nul "nul_name.yaml;key 'name';is not printable text" ${HIL_RIG} run ${BADCFG}/nul_name.yaml ${_opts})
hil_bad_input(rig_bad_scenario_directory "scenarios;is a directory;expected a scenario file" ${HIL_RIG} run ${PROJECT_SOURCE_DIR}/rig/scenarios ${_opts})
hil_bad_input(rig_bad_scenario_missing "no-such.yaml;does not exist;expected a scenario file" ${HIL_RIG} run ${BADCFG}/no-such.yaml ${_opts})
hil_bad_input(rig_bad_rig_missing "--rig;no-such-rig.yaml;does not exist;expected a rig file" ${_run} --rig ${BADCFG}/no-such-rig.yaml)
hil_bad_input(node_bad_truth_period_nan "--truth-period;'nan';expected seconds" $<TARGET_FILE:hil-monitor> --truth-period nan)
hil_bad_input(node_bad_watchdog_nan "--watchdog;'nan';expected seconds" $<TARGET_FILE:hil-master> --watchdog nan)
# --out '' wrote logs/ and scenario.yaml into the current folder before failing: now nothing.
add_test(NAME rig_bad_out_empty
         COMMAND bash -c "d=$(mktemp -d) && cd \"$d\" && \"$0\" run --out '' --no-progress 2>err; rc=$?; \
                 grep -q \"value '' is empty\" err || { cat err; exit 1; }; rm err; \
                 left=$(ls -A); [ \"$rc\" = 2 ] && [ -z \"$left\" ] || { echo \"rc $rc, left: $left\"; exit 1; }"
                 ${HIL_RIG})
set_tests_properties(rig_bad_out_empty PROPERTIES LABELS system)

# Traffic from outside the rig during a lockstep run: the run goes on and passes, the traffic
# is counted per node and port (rig_outside_traffic.sh).
set(HIL_CAN_INJECT ${CMAKE_CURRENT_LIST_DIR}/can_inject.py)
foreach(mode unknown-ids flood random nmt-stop rpdo-zero sensors command)
  add_test(NAME rig_outside_${mode}
           COMMAND ${HIL_LEASE} bash ${CMAKE_CURRENT_LIST_DIR}/rig_outside_traffic.sh ${mode} $<TARGET_FILE:hil-rig>
                   $<TARGET_FILE:forge_sample> ${HIL_CAN_INJECT} ${HIL_SHORT_LOCKSTEP} ${HIL_RIG_RUNS}/outside-${mode} {domain})
  set_tests_properties(rig_outside_${mode} PROPERTIES LABELS system TIMEOUT 300 RUN_SERIAL TRUE FIXTURES_REQUIRED rig_clean)
endforeach()

# A node paused in lockstep (rig_node_paused.sh); every node stops within 1 s of SIGTERM,
# joining and running (node_stop_on_sigterm.sh).
add_test(NAME rig_node_paused
         COMMAND ${HIL_LEASE} bash ${CMAKE_CURRENT_LIST_DIR}/rig_node_paused.sh $<TARGET_FILE:hil-rig> ${HIL_SHORT_LOCKSTEP}
                 ${HIL_RIG_RUNS}/paused {domain})
set_tests_properties(rig_node_paused PROPERTIES LABELS system TIMEOUT 300 RUN_SERIAL TRUE FIXTURES_REQUIRED rig_clean)
add_test(NAME node_stop_on_sigterm
         COMMAND ${HIL_LEASE} bash ${CMAKE_CURRENT_LIST_DIR}/node_stop_on_sigterm.sh ${CMAKE_BINARY_DIR}/bin
                 ${HIL_RIG_RUNS}/sigterm {domain})
set_tests_properties(node_stop_on_sigterm PROPERTIES LABELS system TIMEOUT 120 FIXTURES_REQUIRED rig_clean)

# DDS Security (rig_secured.sh): the default scenario and dds_loss (hil-faultbox) secured in lockstep, a short dive secured in
# real time while participants without a certificate or with another node's permissions try to
# command the rig, publish its sensor readings or its winch instructions and fail; tampered and
# expired permissions refused at start. Leased below 230: Cyclone's access control takes no
# higher domain id.
add_test(NAME rig_secured
         COMMAND ${HIL_LEASE} --count 2 --highest 229 bash ${CMAKE_CURRENT_LIST_DIR}/rig_secured.sh $<TARGET_FILE:hil-rig>
                 $<TARGET_FILE:forge_sample> $<TARGET_FILE:hil-master> ${PROJECT_SOURCE_DIR}/rig/rig.yaml
                 ${CMAKE_CURRENT_LIST_DIR}/scenarios/short_dive.yaml ${PROJECT_SOURCE_DIR}/rig/scenarios/faults/dds_loss.yaml
                 ${HIL_RIG_RUNS}/secured {domain})
set_tests_properties(rig_secured PROPERTIES LABELS "system;security" TIMEOUT 400 RUN_SERIAL TRUE
                     FIXTURES_REQUIRED rig_clean)
