cmake_minimum_required(VERSION 3.25)
project(hil_rig VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The closed loop must run >1000x faster than real time: inline the plant's inner loop across
# its translation units.
include(CheckIPOSupported)
check_ipo_supported(RESULT HIL_IPO_SUPPORTED OUTPUT HIL_IPO_MESSAGE)
if(HIL_IPO_SUPPORTED AND CMAKE_BUILD_TYPE STREQUAL "Release")
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
endif()

option(HIL_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(HIL_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
if(HIL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
# The libFuzzer targets (tests/fuzz) in a build tree of their own, configured with
# clang: CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DHIL_FUZZ=ON ...; build fuzz_targets.
option(HIL_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; target fuzz_targets)" OFF)
if(HIL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HIL_FUZZ needs clang: configure with CC=clang-14 CXX=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)
# sqrt and exp need not set errno: lets them inline (the plant calls them ~100 times a step).
add_compile_options(-fno-math-errno)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(GTest REQUIRED)
# Recordings: zstd chunks written and read, lz4 chunks read (MCAP), CRC-32 (zlib).
find_package(zstd REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
if(HIL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(config)
add_subdirectory(simulator)
add_subdirectory(controller)
# The contract between nodes: DDS types and transports, the CAN network.
if(EXISTS ${PROJECT_SOURCE_DIR}/idl/CMakeLists.txt)
  add_subdirectory(idl)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/interfaces/CMakeLists.txt)
  add_subdirectory(interfaces)
endif()
add_subdirectory(rig)

enable_testing()
add_subdirectory(tests)
