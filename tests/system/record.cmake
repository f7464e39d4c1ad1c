# Issue 5: recordings (label system). Included from tests/CMakeLists.txt after rig.cmake.
#   record_default_mcap   the default run's MCAP read by @mcap/core: a channel and a schema per
#                         topic, counts equal to hil-monitor's own, log times never go back
#   record_kill_monitor   hil-monitor killed by SIGKILL mid-run: its file still reads back
# Both need node and `npm ci --prefix tests/js` (rig/setup.sh test does it).
find_program(HIL_NODE_JS node)
set(HIL_JS_DIR ${PROJECT_SOURCE_DIR}/tests/js)
if(NOT HIL_NODE_JS)
  set(HIL_NODE_JS node)  # the tests then fail saying so, rather than vanish
endif()
add_test(NAME record_default_mcap
         COMMAND ${HIL_NODE_JS} mcap_check.mjs ${HIL_RIG_RUNS}/default-1/recording.mcap
                 --counts ${HIL_RIG_RUNS}/default-1/recording.mcap.counts.json
         WORKING_DIRECTORY ${HIL_JS_DIR})
set_tests_properties(record_default_mcap PROPERTIES LABELS system FIXTURES_REQUIRED rig_default TIMEOUT 300)
add_test(NAME record_kill_monitor
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/record_kill_monitor.sh $<TARGET_FILE:hil-rig>
                 ${HIL_SHORT_DIVE} ${HIL_RIG_RUNS}/kill-monitor 188 ${HIL_JS_DIR})
set_tests_properties(record_kill_monitor PROPERTIES LABELS system TIMEOUT 180 RUN_SERIAL TRUE
                     FIXTURES_REQUIRED rig_clean)

# Bad input: a recording or log that cannot be written is bad configuration (exit 2, the path named).
hil_bad_input(record_bad_mcap_path "--record;/nonexistent/dir/x.mcap;No such file"
              $<TARGET_FILE:hil-monitor> --record /nonexistent/dir/x.mcap --domain 189)
hil_bad_input(record_bad_series_path "--series;/nonexistent/dir/s.csv;cannot open"
              $<TARGET_FILE:hil-monitor> --series /nonexistent/dir/s.csv --domain 189)
hil_bad_input(record_bad_can_log_path "--can-log;/nonexistent/dir/can.log;No such file"
              $<TARGET_FILE:hil-simulator> --can-log /nonexistent/dir/can.log --domain 189
              --can udp://21890@127.0.0.1:21891)
