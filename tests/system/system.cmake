# System tests: the hil-rig executable end to end.
set(HIL_RIG $<TARGET_FILE:hil-rig>)
set(R1 ${CMAKE_CURRENT_BINARY_DIR}/reproduce1.json)
set(R2 ${CMAKE_CURRENT_BINARY_DIR}/reproduce2.json)
# The first run also writes the figures, into folders that do not exist yet (as README
# command 1 does).
add_test(NAME reproduce_out_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${CMAKE_CURRENT_BINARY_DIR}/reproduce-out
         ${CMAKE_CURRENT_BINARY_DIR}/dive-out)
set_tests_properties(reproduce_out_clean PROPERTIES FIXTURES_SETUP reproduce_clean LABELS system)
add_test(NAME reproduce_run COMMAND hil-rig reproduce --json ${R1}
         --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce-out/figures)
add_test(NAME reproduce_run_again COMMAND hil-rig reproduce --json ${R2})
set_tests_properties(reproduce_run reproduce_run_again PROPERTIES FIXTURES_SETUP reproduce LABELS system
                     FIXTURES_REQUIRED reproduce_clean RUN_SERIAL TRUE TIMEOUT 600)

add_executable(reproduce_acceptance_test system/reproduce_acceptance_test.cpp)
target_include_directories(reproduce_acceptance_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(reproduce_acceptance_test PRIVATE hil_reproduce_loader GTest::gtest_main nlohmann_json::nlohmann_json)
gtest_discover_tests(reproduce_acceptance_test
  PROPERTIES FIXTURES_REQUIRED reproduce LABELS system
             ENVIRONMENT "HIL_REPRODUCE_DIR=${CMAKE_CURRENT_BINARY_DIR}")
# Bad input: exit code 2 and one message naming the file/flag, the value and what was expected.
set(BAD ${CMAKE_CURRENT_BINARY_DIR}/bad_params)
file(MAKE_DIRECTORY ${BAD})
file(READ ${PROJECT_SOURCE_DIR}/config/params.yaml HIL_PARAMS_TEXT)
string(REPLACE "inertia_kg_m2: 152.06" "inertia_kg_m2: -152.06" neg "${HIL_PARAMS_TEXT}")
file(WRITE ${BAD}/negative.yaml "${neg}")
string(REPLACE "inertia_kg_m2: 152.06" "inertia_kg_m2: heavy" nonnum "${HIL_PARAMS_TEXT}")
file(WRITE ${BAD}/non_numeric.yaml "${nonnum}")
string(REGEX REPLACE "\n  inertia_kg_m2: [^\n]*" "" missing "${HIL_PARAMS_TEXT}")
file(WRITE ${BAD}/missing.yaml "${missing}")
string(REPLACE "inertia_kg_m2: 152.06" "inertia_kg_m2: 152.06\n  inertia_kgm2: 1.0" unknown "${HIL_PARAMS_TEXT}")
file(WRITE ${BAD}/unknown.yaml "${unknown}")
function(hil_bad_input name match)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} "-DCMD=${ARGN}" -DCODE=2 "-DMATCH=${match}"
           -P ${CMAKE_CURRENT_SOURCE_DIR}/system/expect_exit.cmake)
  set_tests_properties(${name} PROPERTIES LABELS system)
endfunction()
hil_bad_input(cli_params_negative "negative.yaml;winch.inertia_kg_m2;-152.06;expected" ${HIL_RIG} dive --params ${BAD}/negative.yaml)
hil_bad_input(cli_params_non_numeric "non_numeric.yaml;winch.inertia_kg_m2;heavy;expected" ${HIL_RIG} dive --params ${BAD}/non_numeric.yaml)
hil_bad_input(cli_params_missing "missing.yaml;winch.inertia_kg_m2;missing;expected" ${HIL_RIG} dive --params ${BAD}/missing.yaml)
hil_bad_input(cli_params_unknown "unknown.yaml;winch.inertia_kgm2;expected" ${HIL_RIG} dive --params ${BAD}/unknown.yaml)
hil_bad_input(cli_flag_non_numeric "--speed;fast;expected" ${HIL_RIG} dive --speed fast)
hil_bad_input(cli_flag_out_of_range "--speed;9;expected" ${HIL_RIG} dive --speed 9)
hil_bad_input(cli_flag_unknown "--sped;1.5;expected one of" ${HIL_RIG} dive --sped 1.5)
hil_bad_input(cli_params_missing_file "--params;/nonexistent/params.yaml;does not exist. expected a parameter file" ${HIL_RIG} dive --params /nonexistent/params.yaml)
hil_bad_input(cli_controller_bad "--controller;lqr;{arbfnn-bsmc, pid}" ${HIL_RIG} dive --controller lqr)

add_test(NAME cli_help COMMAND hil-rig dive --help)
set_tests_properties(cli_help PROPERTIES LABELS system PASS_REGULAR_EXPRESSION "--controller")
add_test(NAME cli_dive_default COMMAND hil-rig dive --json ${CMAKE_CURRENT_BINARY_DIR}/dive-out/new/dive.json
         --out ${CMAKE_CURRENT_BINARY_DIR}/dive-out/figures)
set_tests_properties(cli_dive_default PROPERTIES LABELS system FIXTURES_REQUIRED reproduce_clean PASS_REGULAR_EXPRESSION "depth \\(< 0.5 m\\) met")

# The docs name every parameter (docs against code).
add_test(NAME docs_cover_params COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/system/docs_cover_params.cmake)
set_tests_properties(docs_cover_params PROPERTIES LABELS system)

# Docs and comments say what is: no tracker references, stage labels, dates or narration.
add_test(NAME no_narrative COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/system/no_narrative.cmake)
set_tests_properties(no_narrative PROPERTIES LABELS unit)

# Every tracked C++ file is formatted as .clang-format says (clang-format-14 --dry-run -Werror);
# the failure lists the files and how to format them.
add_test(NAME format_check COMMAND bash ${PROJECT_SOURCE_DIR}/tests/format_check.sh)
set_tests_properties(format_check PROPERTIES LABELS unit)

# The controller contains no simulator code (includes and links).
add_test(NAME controller_links_no_simulator COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/system/controller_links_no_simulator.cmake)
set_tests_properties(controller_links_no_simulator PROPERTIES LABELS system)

# config/ includes no other room; its one error type depends on the standard library alone.
add_test(NAME config_depends_on_nothing COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/system/config_depends_on_nothing.cmake)
set_tests_properties(config_depends_on_nothing PROPERTIES LABELS system)

# The interface control document names every IDL type and every DBC message, ID and signal.
add_test(NAME icd_matches_contract COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/system/icd_matches_contract.cmake)
set_tests_properties(icd_matches_contract PROPERTIES LABELS system)

# The figures the first reproduce run drew: every PNG of docs/reproduce.md's list exists.
add_test(NAME reproduce_figures_written COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_BINARY_DIR}/reproduce-out/figures
         -P ${CMAKE_CURRENT_SOURCE_DIR}/system/expect_figures.cmake)
set_tests_properties(reproduce_figures_written PROPERTIES LABELS system FIXTURES_REQUIRED reproduce)
