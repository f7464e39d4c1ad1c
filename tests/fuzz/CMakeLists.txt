# Fuzz targets of every parser of outside input (docs/operating.md, "Fuzzing").
#
# With HIL_FUZZ (a build tree of its own, configured with clang-14; the top-level CMakeLists.txt
# then compiles everything with -fsanitize=fuzzer-no-link,address,undefined): one libFuzzer
# executable fuzz_<target> per target, all built by the custom target fuzz_targets, and a ctest
# fuzz_<target> (label `fuzz`) that runs it HIL_FUZZ_CTEST_SECONDS over its committed corpus and
# regressions, writing new inputs and any crash into the build tree only.
#
# Without it (the normal and the ASan/UBSan builds, g++): fuzz_replay_<target>, the same entry
# point with replay_main.cpp, and a ctest fuzz_replay_<target> (label `unit`) that runs every
# committed corpus file and crash reproducer through it.
#
# tests/fuzz/run.sh SECONDS [TARGET...] runs the targets for longer (the campaign).

set(HIL_FUZZ_CTEST_SECONDS 15 CACHE STRING "seconds each fuzz target runs in its ctest (label fuzz)")
set(_fuzz_src ${CMAKE_CURRENT_SOURCE_DIR})

if(HIL_FUZZ)
  add_custom_target(fuzz_targets)
endif()

# hil_fuzz_target(NAME LIBRARY...): the target NAME (source NAME_fuzz.cpp, corpus corpus/NAME,
# reproducers regressions/NAME, dictionary dict/NAME.dict if there is one), if its libraries are
# part of this build.
function(hil_fuzz_target name)
  foreach(lib ${ARGN})
    if(NOT TARGET ${lib})
      message(STATUS "fuzz target ${name}: ${lib} is not built here, left out")
      return()
    endif()
  endforeach()
  set(inputs ${_fuzz_src}/corpus/${name})
  if(EXISTS ${_fuzz_src}/regressions/${name})
    list(APPEND inputs ${_fuzz_src}/regressions/${name})
  endif()
  if(HIL_FUZZ)
    add_executable(fuzz_${name} ${_fuzz_src}/${name}_fuzz.cpp)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_targets fuzz_${name})
    set(work ${CMAKE_CURRENT_BINARY_DIR}/ctest/${name})
    file(MAKE_DIRECTORY ${work}/new)
    set(dict)
    if(EXISTS ${_fuzz_src}/dict/${name}.dict)
      set(dict -dict=${_fuzz_src}/dict/${name}.dict)
    endif()
    add_test(NAME fuzz_${name}
             COMMAND fuzz_${name} -max_total_time=${HIL_FUZZ_CTEST_SECONDS} -timeout=10 -rss_limit_mb=2048
                     -print_final_stats=1 -artifact_prefix=${work}/ ${dict} ${work}/new ${inputs})
    set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  else()
    add_executable(fuzz_replay_${name} ${_fuzz_src}/${name}_fuzz.cpp ${_fuzz_src}/replay_main.cpp)
    add_test(NAME fuzz_replay_${name} COMMAND fuzz_replay_${name} ${inputs})
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS unit TIMEOUT 120)
  endif()
  if(HIL_FUZZ)
    set(t fuzz_${name})
  else()
    set(t fuzz_replay_${name})
  endif()
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${t} PRIVATE ${ARGN})
endfunction()

hil_fuzz_target(can_codec hil_can_codec)
hil_fuzz_target(canopen hil_can_codec)
hil_fuzz_target(lockstep_frames hil_can_codec)
hil_fuzz_target(cannelloni hil_can_bus)
hil_fuzz_target(candump hil_can_codec)
hil_fuzz_target(mcap_reader hil_record)
hil_fuzz_target(params hil_params_loader)
hil_fuzz_target(scenario hil_scenario)
hil_fuzz_target(rig_config hil_launch)
hil_fuzz_target(panel_protocol hil_panel_protocol)
hil_fuzz_target(dds_validate hil_dds)

# The MCAP seed of corpus/mcap_reader: a few messages of a real recording, written again by the
# rig's own McapWriter (mcap_seed RECORDING OUT.mcap [MESSAGES]). Not run by the tests.
if(TARGET hil_record AND NOT HIL_FUZZ)
  add_executable(fuzz_mcap_seed EXCLUDE_FROM_ALL ${_fuzz_src}/mcap_seed.cpp)
  target_link_libraries(fuzz_mcap_seed PRIVATE hil_record)
endif()
