# The configuration room depends on no other: no file under config/ includes a header of
# interfaces/, controller/, simulator/ or rig/ (interfaces/ and the nodes include config/, the
# one arrow between the rooms), and config/config_error.hpp, which every loader and every main
# uses, includes standard headers only.
# Usage: cmake -DSRC=<source dir> -P config_depends_on_nothing.cmake
cmake_minimum_required(VERSION 3.25)
set(problems "")
file(GLOB_RECURSE sources ${SRC}/config/*.cpp ${SRC}/config/*.hpp)
foreach(f IN LISTS sources)
  file(STRINGS ${f} inc REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<](interfaces|controller|simulator|rig)/")
  foreach(l IN LISTS inc)
    file(RELATIVE_PATH r ${SRC} ${f})
    string(APPEND problems "\n  ${r}: ${l}")
  endforeach()
endforeach()
file(STRINGS ${SRC}/config/config_error.hpp inc REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
foreach(l IN LISTS inc)
  string(APPEND problems "\n  config/config_error.hpp: ${l} (standard headers only)")
endforeach()
if(problems)
  message(FATAL_ERROR "config/ depends on another room:${problems}")
endif()
list(LENGTH sources n)
message(STATUS "ok: ${n} files under config/ include nothing from interfaces/, controller/, simulator/ or rig/")
