add_subdirectory(report)
add_subdirectory(record)
add_subdirectory(web)
add_subdirectory(faultbox)
add_subdirectory(security)

add_library(hil_closed_loop scenario/closed_loop.cpp)
target_include_directories(hil_closed_loop PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_closed_loop PUBLIC hil_world hil_plant hil_sensors hil_diving_controller hil_winch_speed_loop
                      hil_winch_units)

add_library(hil_benches scenario/benches.cpp)
target_link_libraries(hil_benches PUBLIC hil_closed_loop hil_winch_test_stand hil_report)


add_library(hil_rig_commands cli/commands.cpp)
target_link_libraries(hil_rig_commands PUBLIC hil_benches hil_params_loader hil_reproduce_loader hil_clock
                      nlohmann_json::nlohmann_json)

add_executable(hil-rig cli/main.cpp)
target_link_libraries(hil-rig PRIVATE hil_rig_commands hil_pki CLI11::CLI11)

# hil-monitor: the monitoring center; its requirements evaluation is a pure library.
add_library(hil_requirements monitor/requirements.cpp)
target_include_directories(hil_requirements PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_requirements PUBLIC hil_scenario hil_mission)

# The private channel on which hil-rig takes the verdict of the monitor it started.
add_library(hil_verdict_channel monitor/verdict_channel.cpp)
target_include_directories(hil_verdict_channel PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_verdict_channel PUBLIC hil_idl hil_dds_json nlohmann_json::nlohmann_json)

# The monitoring center's components, each a library with its unit test (tests/unit/monitor.cmake).
add_library(hil_sequence_gaps monitor/sequence_gaps.cpp)
target_include_directories(hil_sequence_gaps PUBLIC ${PROJECT_SOURCE_DIR})

# A scenario's expectations, judged on the series' rows.
add_library(hil_expectations monitor/expectations.cpp)
target_include_directories(hil_expectations PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_expectations PUBLIC hil_scenario)

add_library(hil_series_writer monitor/series_writer.cpp)
target_include_directories(hil_series_writer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_series_writer PUBLIC hil_idl hil_expectations PRIVATE hil_panel_protocol)

# The controllers' reactions to a scenario's faults, judged as the run goes.
add_library(hil_reactions monitor/reactions.cpp)
target_include_directories(hil_reactions PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_reactions PUBLIC hil_requirements hil_scenario)

add_library(hil_verdict monitor/verdict.cpp)
target_link_libraries(hil_verdict PUBLIC hil_requirements hil_reactions hil_expectations hil_idl)

add_library(hil_lockstep_inputs monitor/lockstep_inputs.cpp)
target_link_libraries(hil_lockstep_inputs PUBLIC hil_node hil_idl)

add_library(hil_liveness_watch monitor/liveness_watch.cpp)
target_include_directories(hil_liveness_watch PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_liveness_watch PUBLIC hil_idl)

add_library(hil_panel_bridge monitor/panel_bridge.cpp)
target_link_libraries(hil_panel_bridge PUBLIC hil_panel_protocol hil_params hil_idl PRIVATE spdlog::spdlog)

# hil-monitor: the node wires the components to DDS, the recording, the verdict channel and the panel.
add_executable(hil-monitor monitor/node/monitor_main.cpp monitor/node/monitor_node.cpp)
target_link_libraries(hil-monitor PRIVATE hil_node hil_requirements hil_idl hil_topic_recorder hil_verdict_channel
                      hil_panel_protocol hil_panel_server hil_sequence_gaps hil_series_writer hil_verdict
                      hil_liveness_watch hil_panel_bridge hil_lockstep_inputs hil_digest hil_build_info
                      hil_foxglove_server hil_idl_text)
add_dependencies(hil-monitor hil_panel_www)
target_compile_definitions(hil-monitor PRIVATE HIL_WEB_ROOT="${HIL_WEB_ROOT}")

# hil-rig run / test: the launcher (rig/rig.yaml compiled in).
set(HIL_RIG_YAML_CPP ${CMAKE_CURRENT_BINARY_DIR}/rig_yaml_embedded.cpp)
hil_embed_yaml(${CMAKE_CURRENT_SOURCE_DIR}/rig.yaml DefaultRigYaml ${HIL_RIG_YAML_CPP})
# JUnit XML, and what became of a run (its outcome, its JUnit suite, selection and fault coverage).
add_library(hil_junit launch/junit.cpp)
target_include_directories(hil_junit PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_junit PRIVATE hil_file)
add_library(hil_outcome launch/outcome.cpp)
target_link_libraries(hil_outcome PUBLIC hil_junit nlohmann_json::nlohmann_json PRIVATE hil_scenario)

add_library(hil_launch launch/rig_config.cpp launch/process.cpp launch/output.cpp launch/run.cpp
            launch/test_folder.cpp launch/replay.cpp ${HIL_RIG_YAML_CPP})
target_include_directories(hil_launch PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_launch PUBLIC hil_node hil_file hil_verdict_channel hil_scenario hil_idl hil_run_report nlohmann_json::nlohmann_json
                      hil_record hil_topic_recorder hil_can_channel hil_dds_cdr hil_dds_json hil_domain_lease
                      hil_can_frames_idl hil_pki hil_dds_security hil_outcome hil_digest)
target_link_libraries(hil-rig PRIVATE hil_launch)

# Every node next to the others, where hil-rig looks for them (build/bin).
set_target_properties(hil-monitor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
