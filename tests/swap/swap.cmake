# Swap test (tests/swap/README.md): the rig's role "speed_controller" played by a stand-alone
# program written against the contract only (hil.idl, hil.dbc, the QoS and lockstep protocol),
# built as its own CMake project at test time. Included from tests/CMakeLists.txt.
#   swap_build                 configures and builds tests/swap/pid_speed_controller (fixture swap_bin)
#   swap_help                  pid-speed-controller --help
#   swap_bad_flag              an unknown flag: exit code 2, one line naming it
#   swap_bad_value             a bad value: exit code 2, one line naming the flag and the value
#   swap_pid_speed_controller  hil-rig runs the default scenario with the swapped-in controller
#   swap_faults                a subset of the fault library with the swapped-in controller
set(HIL_SWAP_SRC ${CMAKE_CURRENT_LIST_DIR}/pid_speed_controller)
set(HIL_SWAP_BUILD ${CMAKE_BINARY_DIR}/swap-build)
set(HIL_SWAP_BIN ${HIL_SWAP_BUILD}/pid-speed-controller)
set(HIL_SWAP_IDL ${PROJECT_SOURCE_DIR}/idl/hil.idl)
set(HIL_SWAP_DBC ${PROJECT_SOURCE_DIR}/interfaces/can/hil.dbc)
set(HIL_SWAP_DDS_XML ${PROJECT_SOURCE_DIR}/interfaces/dds/config/loopback.xml)
set(HIL_SWAP_RIG ${CMAKE_BINARY_DIR}/swap/rig_swap.yaml)
set(HIL_SWAP_RUN ${CMAKE_BINARY_DIR}/swap-run)
configure_file(${CMAKE_CURRENT_LIST_DIR}/rig_swap.yaml.in ${HIL_SWAP_RIG} @ONLY)

set(_swap_extra)
if(CycloneDDS_DIR)
  list(APPEND _swap_extra -DCycloneDDS_DIR=${CycloneDDS_DIR})
endif()
add_test(NAME swap_build
         COMMAND ${CMAKE_COMMAND} -DSRC=${HIL_SWAP_SRC} -DBUILD=${HIL_SWAP_BUILD} -DHIL_IDL=${HIL_SWAP_IDL}
                 -DHIL_DBC=${HIL_SWAP_DBC} "-DGENERATOR=${CMAKE_GENERATOR}" "-DEXTRA=${_swap_extra}"
                 -P ${CMAKE_CURRENT_LIST_DIR}/build_swap.cmake)
set_tests_properties(swap_build PROPERTIES LABELS system TIMEOUT 600 FIXTURES_SETUP swap_bin)

add_test(NAME swap_help COMMAND ${HIL_SWAP_BIN} --help)
set_tests_properties(swap_help PROPERTIES LABELS system FIXTURES_REQUIRED swap_bin
                     PASS_REGULAR_EXPRESSION "Usage: pid-speed-controller --name NAME --mode lockstep\\|realtime")

add_test(NAME swap_bad_flag
         COMMAND ${CMAKE_COMMAND} "-DCMD=${HIL_SWAP_BIN};--name;x;--bogus;1" -DCODE=2 "-DMATCH=--bogus"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/system/expect_exit.cmake)
add_test(NAME swap_bad_value
         COMMAND ${CMAKE_COMMAND} "-DCMD=${HIL_SWAP_BIN};--name;x;--mode;lockstep;--domain;abc" -DCODE=2
                 "-DMATCH=--domain;'abc';expected" -P ${CMAKE_CURRENT_SOURCE_DIR}/system/expect_exit.cmake)
set_tests_properties(swap_bad_flag swap_bad_value PROPERTIES LABELS system FIXTURES_REQUIRED swap_bin)

# One rig at a time (RUN_SERIAL); hil-rig leases its own DDS domain (and so its own CAN UDP
# ports).
add_test(NAME swap_pid_speed_controller
         COMMAND $<TARGET_FILE:hil-rig> run --rig ${HIL_SWAP_RIG} --out ${HIL_SWAP_RUN} --no-progress)
set_tests_properties(swap_pid_speed_controller PROPERTIES LABELS system TIMEOUT 300 RUN_SERIAL TRUE
                     FIXTURES_REQUIRED swap_bin)

# A subset of the fault library with the swapped-in controller (swap_faults.sh says which).
add_test(NAME swap_faults
         COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/swap_faults.sh $<TARGET_FILE:hil-rig> ${HIL_SWAP_RIG}
                 ${PROJECT_SOURCE_DIR}/rig/scenarios/faults ${CMAKE_BINARY_DIR}/swap-faults)
set_tests_properties(swap_faults PROPERTIES LABELS system TIMEOUT 900 RUN_SERIAL TRUE FIXTURES_REQUIRED swap_bin)

# The swapped-in controller with DDS Security: its --dds-xml given the speed_controller identity's
# secured profile, every other node secured too (swap_secured.sh).
add_test(NAME swap_secured
         COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/swap_secured.sh $<TARGET_FILE:hil-rig> ${HIL_SWAP_RIG}
                 ${PROJECT_SOURCE_DIR}/tests/system/scenarios/short_lockstep.yaml ${CMAKE_BINARY_DIR}/swap-secured)
set_tests_properties(swap_secured PROPERTIES LABELS "system;security" TIMEOUT 300 RUN_SERIAL TRUE
                     FIXTURES_REQUIRED swap_bin)
