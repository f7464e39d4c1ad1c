# Unit tests of the monitoring center's components (rig/monitor), label `unit`; ctest names
# start with monitor_. Included from tests/CMakeLists.txt.
#   monitor_sequence_gaps   SequenceGaps: samples lost, from the gaps in seq
#   monitor_series_writer   SeriesWriter: the run report's CSV, rows matched by time in lockstep
#   monitor_verdict         PackVerdict: hil/verdict from the requirements
#   monitor_expectations    ExpectationMonitor and the scenario's `expect`: signal bounds on the series' rows
#   monitor_lockstep_inputs LockstepInputs: a lockstep step's ground truth and mission status
#   monitor_liveness_watch  LivenessWatch: nodes stopped (simulated / wall-clock time), overruns
#   monitor_panel_bridge    PanelBridge, PanelInbox, PanelHelloJson: the panel's commands and answers
if(NOT TARGET hil_panel_bridge)
  return()
endif()
hil_unit_test(monitor_sequence_gaps monitor_sequence_gaps_test.cpp hil_sequence_gaps)
hil_unit_test(monitor_series_writer monitor_series_writer_test.cpp hil_series_writer)
hil_unit_test(monitor_verdict monitor_verdict_test.cpp hil_verdict hil_params_loader)
hil_unit_test(monitor_expectations monitor_expectations_test.cpp hil_expectations hil_params_loader)
hil_unit_test(monitor_lockstep_inputs monitor_lockstep_inputs_test.cpp hil_lockstep_inputs)
hil_unit_test(monitor_liveness_watch monitor_liveness_watch_test.cpp hil_liveness_watch)
hil_unit_test(monitor_panel_bridge monitor_panel_bridge_test.cpp hil_panel_bridge)
