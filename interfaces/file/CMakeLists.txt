# Files a run's verdict depends on: written whole or not at all, every failure named.
add_library(hil_file STATIC write_file.cpp)
target_include_directories(hil_file PUBLIC ${PROJECT_SOURCE_DIR})
