# Recordings (label system). Included from tests/CMakeLists.txt after rig.cmake.
#   record_default_mcap   the default run's MCAP read by @mcap/core's streaming and indexed
#                         readers, every message decoded by @foxglove/omgidl-serialization:
#                         counts equal to hil-monitor's own, log times never go back, the
#                         metadata and attachments, the can/plant channel equal to can.log
#   record_kill_monitor   hil-monitor killed by SIGKILL mid-run: its file still reads back
#   record_foreign_mcap   hil-rig replay of a file @mcap/core wrote, with zstd and lz4 chunks
#   replay_recorded_can   hil-rig replay --can sends the recording's can/plant channel whole
#   foxglove_live         a @foxglove/ws-protocol client on hil-monitor's Foxglove WebSocket,
#                         during a real-time and a lockstep run
# They need node and `npm ci --prefix tests/js` (rig/setup.sh test does it); record_foreign_mcap
# also Debian's lz4 command.
find_program(HIL_NODE_JS node)
set(HIL_JS_DIR ${PROJECT_SOURCE_DIR}/tests/js)
if(NOT HIL_NODE_JS)
  set(HIL_NODE_JS node)  # the tests then fail saying so, rather than vanish
endif()
add_test(NAME record_default_mcap
         COMMAND ${HIL_NODE_JS} mcap_check.mjs ${HIL_RIG_RUNS}/default-1/recording.mcap
                 --counts ${HIL_RIG_RUNS}/default-1/recording.mcap.counts.json
                 --can-log ${HIL_RIG_RUNS}/default-1/can.log
         WORKING_DIRECTORY ${HIL_JS_DIR})
set_tests_properties(record_default_mcap PROPERTIES LABELS system FIXTURES_REQUIRED rig_default TIMEOUT 300)
add_test(NAME record_kill_monitor
         COMMAND ${HIL_LEASE} bash ${CMAKE_CURRENT_SOURCE_DIR}/system/record_kill_monitor.sh $<TARGET_FILE:hil-rig>
                 ${HIL_SHORT_DIVE} ${HIL_RIG_RUNS}/kill-monitor {domain} ${HIL_JS_DIR})
set_tests_properties(record_kill_monitor PROPERTIES LABELS system TIMEOUT 180 RUN_SERIAL TRUE
                     FIXTURES_REQUIRED rig_clean)

add_test(NAME record_foreign_mcap
         COMMAND ${HIL_LEASE} bash ${CMAKE_CURRENT_SOURCE_DIR}/system/record_foreign_mcap.sh $<TARGET_FILE:hil-rig>
                 ${PROJECT_SOURCE_DIR}/idl/hil.idl ${HIL_JS_DIR} ${HIL_RIG_RUNS}/foreign-mcap {domain})
set_tests_properties(record_foreign_mcap PROPERTIES LABELS system TIMEOUT 120 FIXTURES_REQUIRED rig_clean)

add_test(NAME replay_recorded_can
         COMMAND ${HIL_LEASE} bash ${CMAKE_CURRENT_SOURCE_DIR}/system/replay_recorded_can.sh $<TARGET_FILE:hil-rig>
                 ${HIL_SHORT_DIVE} ${HIL_RIG_RUNS}/replay-can {domain})
set_tests_properties(replay_recorded_can PROPERTIES LABELS system TIMEOUT 120 RUN_SERIAL TRUE FIXTURES_REQUIRED rig_clean)
add_test(NAME foxglove_live
         COMMAND ${HIL_LEASE} bash ${CMAKE_CURRENT_SOURCE_DIR}/system/foxglove_live.sh $<TARGET_FILE:hil-rig>
                 ${HIL_SHORT_DIVE} ${HIL_JS_DIR} ${HIL_RIG_RUNS}/foxglove {domain})
set_tests_properties(foxglove_live PROPERTIES LABELS system TIMEOUT 240 RUN_SERIAL TRUE FIXTURES_REQUIRED rig_clean)

# Bad input: a recording or log that cannot be written is bad configuration (exit 2, the path named).
hil_bad_input(record_bad_mcap_path "--record;/nonexistent/dir/x.mcap;No such file"
              $<TARGET_FILE:hil-monitor> --record /nonexistent/dir/x.mcap --domain 189)
hil_bad_input(record_bad_series_path "--series;/nonexistent/dir/s.csv;cannot open"
              $<TARGET_FILE:hil-monitor> --series /nonexistent/dir/s.csv --domain 189)
hil_bad_input(record_bad_can_log_path "--can-log;/nonexistent/dir/can.log;No such file"
              $<TARGET_FILE:hil-simulator> --can-log /nonexistent/dir/can.log --domain 189
              --can udp://21890@127.0.0.1:21891)

# hil-rig replay (rig/launch/replay.hpp):
#   replay_rerecords_the_same_counts  a real-time run of the short dive (one leased domain) records
#                                     recording.mcap; it is replayed at 5x onto the next while
#                                     a second hil-monitor records there: every replayed topic is
#                                     re-recorded as often as it was recorded
#                                     (tests/system/replay_rerecords.sh says what is left out)
add_test(NAME replay_rerecords_the_same_counts
         COMMAND ${HIL_LEASE} --count 2 bash ${CMAKE_CURRENT_SOURCE_DIR}/system/replay_rerecords.sh
                 $<TARGET_FILE:hil-rig> $<TARGET_FILE:hil-monitor> ${HIL_SHORT_DIVE} ${HIL_RIG_RUNS}/replay {domain})
set_tests_properties(replay_rerecords_the_same_counts PROPERTIES LABELS system TIMEOUT 400 RUN_SERIAL TRUE
                     FIXTURES_REQUIRED rig_clean)
# Bad input: exit 2 and one line naming the file or the flag.
hil_bad_input(replay_missing_file "/nonexistent/recording.mcap;No such file"
              ${HIL_RIG} replay /nonexistent/recording.mcap)
hil_bad_input(replay_not_mcap "short_dive.yaml;is not an MCAP file" ${HIL_RIG} replay ${HIL_SHORT_DIVE})
hil_bad_input(replay_speed_zero "--speed;'0';expected a speed factor" ${HIL_RIG} replay ${HIL_SHORT_DIVE} --speed 0)
hil_bad_input(replay_unknown_topic "--topics;'hil/lockstep_tick';expected a comma-separated list"
              ${HIL_RIG} replay ${HIL_SHORT_DIVE} --topics hil/ground_truth,hil/lockstep_tick)
hil_bad_input(replay_can_log_without_can "--can-log;requires --can" ${HIL_RIG} replay ${HIL_SHORT_DIVE}
              --can-log ${HIL_SHORT_DIVE})
hil_bad_input(replay_can_without_channel "foreign_zstd_lz4.mcap;has no CAN channel;--can-log"
              ${HIL_RIG} replay ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/mcap_reader/foreign_zstd_lz4.mcap
              --can udp://21890@127.0.0.1:21891)
