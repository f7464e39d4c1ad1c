# Files a run's verdict depends on: written whole or not at all, every failure named.
add_library(hil_file STATIC write_file.cpp)
target_include_directories(hil_file PUBLIC ${PROJECT_SOURCE_DIR})

# SHA-256 of a run's input files (OpenSSL), and reading a file whole.
find_package(OpenSSL REQUIRED)
add_library(hil_digest STATIC digest.cpp)
target_include_directories(hil_digest PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_digest PRIVATE OpenSSL::Crypto)
