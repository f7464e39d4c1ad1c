# The DDS transport: a C++ RAII layer over Cyclone DDS's C API, the QoS of every topic
# kind, the configuration profiles and the validation of incoming samples.
find_package(CycloneDDS REQUIRED)

# Built-in profiles: the XML files compiled in (dds_create_domain takes the text).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/config/loopback.xml HIL_DDS_LOOPBACK_XML)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/config/multihost.xml HIL_DDS_MULTIHOST_XML)
configure_file(profiles.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/profiles.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             config/loopback.xml config/multihost.xml)

# Cyclone's DDS Security plugins (security.hpp) are found beside libddsc (Debian: its
# libddsc0debian folder); not found, a secured profile names them bare for the dynamic loader.
get_target_property(HIL_DDSC_LIBRARY CycloneDDS::ddsc LOCATION)
get_filename_component(HIL_DDSC_DIR ${HIL_DDSC_LIBRARY} DIRECTORY)
find_path(HIL_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
          HINTS ${HIL_DDSC_DIR} ${HIL_DDSC_DIR}/libddsc0debian NO_DEFAULT_PATH)
if(NOT HIL_DDS_SECURITY_PLUGIN_DIR)
  set(HIL_DDS_SECURITY_PLUGIN_DIR "")
endif()
configure_file(security_plugins.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/security_plugins.cpp @ONLY)
add_library(hil_dds STATIC error.cpp config.cpp qos.cpp validate.cpp dds.cpp security_profile.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/profiles.cpp ${CMAKE_CURRENT_BINARY_DIR}/security_plugins.cpp)
target_include_directories(hil_dds PUBLIC ${PROJECT_SOURCE_DIR})
# hil_idl is an INTERFACE library carrying the generated C: compile it here once (PRIVATE), and
# give users its header directory; they get the descriptors from hil_dds.
target_link_libraries(hil_dds PRIVATE hil_idl PUBLIC CycloneDDS::ddsc hil_clock)
target_include_directories(hil_dds PUBLIC $<TARGET_PROPERTY:hil_idl,INTERFACE_INCLUDE_DIRECTORIES>)

# The IDL types as JSON and their JSON Schemas (recordings, the web panel).
add_library(hil_dds_json STATIC json.cpp)
target_link_libraries(hil_dds_json PUBLIC hil_dds nlohmann_json::nlohmann_json)

# Samples as the CDR bytes DDS carries, and back (recordings, replay, the Foxglove live view).
add_library(hil_dds_cdr STATIC cdr.cpp)
target_link_libraries(hil_dds_cdr PUBLIC hil_dds)

# The helper threads' start: own name and scheduling policy (policy_thread.hpp).
find_package(Threads REQUIRED)
add_library(hil_dds_policy_thread STATIC policy_thread.cpp)
target_include_directories(hil_dds_policy_thread PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_dds_policy_thread PUBLIC Threads::Threads)

# Writes off the control loop: QueuedWriter's ring and the node's WriterThread (writer_thread.hpp).
add_library(hil_dds_writer_thread STATIC writer_thread.cpp)
target_link_libraries(hil_dds_writer_thread PUBLIC hil_dds hil_dds_policy_thread)

# Reads off the control loop: QueuedReader's ring and the node's ReaderThread (reader_thread.hpp).
add_library(hil_dds_reader_thread STATIC reader_thread.cpp)
target_link_libraries(hil_dds_reader_thread PUBLIC hil_dds hil_dds_policy_thread)

# DDS domain ids leased per process (domain_lease.hpp), and the command that holds a lease for
# a shell-script test's life.
add_library(hil_domain_lease STATIC domain_lease.cpp)
target_include_directories(hil_domain_lease PUBLIC ${PROJECT_SOURCE_DIR})
add_executable(hil-domain-lease domain_lease_main.cpp)
target_link_libraries(hil-domain-lease PRIVATE hil_domain_lease)
set_target_properties(hil-domain-lease PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# DDS Security's file checks (security.hpp, CheckSecurityFiles: OpenSSL); the identities and the
# secured profile are in hil_dds.
find_package(OpenSSL REQUIRED)
add_library(hil_dds_security STATIC security.cpp)
target_include_directories(hil_dds_security PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_dds_security PUBLIC hil_dds PRIVATE OpenSSL::Crypto)
