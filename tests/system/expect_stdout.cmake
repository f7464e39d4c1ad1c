# Runs CMD (a ;-list) and checks its exit code is CODE, its stdout (less leading and trailing
# white space) matches every regex in MATCH and none in NOMATCH (;-lists). Usage:
#   cmake -DCMD=... -DCODE=0 -DMATCH=... -DNOMATCH=... -P expect_stdout.cmake
execute_process(COMMAND ${CMD} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(STRIP "${out}" out)
if(NOT rc EQUAL CODE)
  message(FATAL_ERROR "exit code ${rc}, expected ${CODE}\nstdout: ${out}\nstderr: ${err}")
endif()
foreach(m IN LISTS MATCH)
  if(NOT out MATCHES "${m}")
    message(FATAL_ERROR "stdout does not match '${m}':\n${out}")
  endif()
endforeach()
foreach(m IN LISTS NOMATCH)
  if(out MATCHES "${m}")
    message(FATAL_ERROR "stdout matches '${m}':\n${out}")
  endif()
endforeach()
message(STATUS "ok: exit ${rc}: ${out}")
