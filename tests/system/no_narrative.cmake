# Docs, comments, CMake and scripts say what is: no tracked text file holds a project-tracker
# reference ("issue 4", "what the issue asks"), a work-stage label ("stop 11"), a date
# (year-month-day) or narration of earlier states ("as measured before", "previously", "no
# longer", "used to " as in "it used to divide"). History belongs in commit messages. Years alone
# (the paper's citations, "IEEE Access 2018") and year-month pairs (JSON Schema's "draft 2020-12")
# do not match. Left out: binary files, lock files written by npm, and this file. Prints
# file:line: text for every match.
# Usage: cmake -DSRC=<source dir> -P no_narrative.cmake
cmake_minimum_required(VERSION 3.25)
find_package(Git QUIET)
if(NOT GIT_FOUND OR NOT EXISTS ${SRC}/.git)
  # A source tree without its Git history (an unpacked archive) has no list of tracked files.
  message(STATUS "no_narrative: skipped, ${SRC} is not a Git work tree")
  return()
endif()

set(patterns
    "stop [0-9]+"
    "issues? #?[0-9]+"
    "20[0-9][0-9]-[01][0-9]-[0-3][0-9]"
    "as measured before"
    "previously"
    "no longer"
    "used to "
    "(the|this) issue([^r]|$)")
list(JOIN patterns "|" regex)
set(strong "${patterns}")
list(REMOVE_ITEM strong "used to ")
list(JOIN strong "|" strong)
# -I: binary files (fuzz corpora, recordings) are left out.
execute_process(
  COMMAND ${GIT_EXECUTABLE} -C ${SRC} grep -n -I -i -E "${regex}" --
          . ":(exclude)*package-lock.json" ":(exclude)tests/system/no_narrative.cmake"
  OUTPUT_VARIABLE out
  ERROR_VARIABLE err
  RESULT_VARIABLE rc)
if(rc GREATER 1)
  message(FATAL_ERROR "no_narrative: git grep in ${SRC} failed (exit ${rc}): ${err}")
endif()

# "is used to", "are used to" ... say what a thing is for, not what it did once.
string(REPLACE ";" "\\;" out "${out}")
string(REPLACE "\n" ";" lines "${out}")
set(found "")
set(count 0)
foreach(line IN LISTS lines)
  if(line STREQUAL "")
    continue()
  endif()
  string(TOLOWER "${line}" lower)
  if(NOT lower MATCHES "${strong}" AND lower MATCHES "(is|are|be|been|being|was|were|get|gets|got) used to ")
    continue()
  endif()
  string(APPEND found "\n  ${line}")
  math(EXPR count "${count} + 1")
endforeach()
if(count GREATER 0)
  message(FATAL_ERROR "no_narrative: ${count} line(s) name a tracker issue, a stage label, a date or an "
                      "earlier state; say what is instead:${found}")
endif()
message(STATUS "no_narrative: no tracker references, stage labels, dates or narration in tracked files")
