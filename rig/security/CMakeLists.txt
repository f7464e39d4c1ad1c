# hil-rig pki: the PKI of a secured rig, made with the openssl command (pki.hpp).
add_library(hil_pki pki.cpp)
target_include_directories(hil_pki PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_pki PUBLIC hil_dds_security PRIVATE hil_dds hil_clock)
