# Configures and builds the stand-alone pid_speed_controller project (the swap_build test).
# Usage: cmake -DSRC=... -DBUILD=... -DHIL_IDL=... -DHIL_DBC=... [-DGENERATOR=...] [-DEXTRA=...]
#        -P build_swap.cmake
foreach(v SRC BUILD HIL_IDL HIL_DBC)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "build_swap.cmake: -D${v}=... missing")
  endif()
endforeach()
set(gen)
if(GENERATOR)
  set(gen -G "${GENERATOR}")
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} -S ${SRC} -B ${BUILD} ${gen} -DCMAKE_BUILD_TYPE=Release
          -DHIL_IDL=${HIL_IDL} -DHIL_DBC=${HIL_DBC} ${EXTRA}
  COMMAND_ECHO STDOUT
  COMMAND_ERROR_IS_FATAL ANY)
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD} -j1
                COMMAND_ECHO STDOUT
                COMMAND_ERROR_IS_FATAL ANY)
