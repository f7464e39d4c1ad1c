# The monitoring center's web application: the panel protocol (pure), the Beast
# server hil-monitor embeds, and the front end (www/) with uPlot from the npm registry.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)

# What a browser may send and what it is sent: parsing, checks, JSON. No I/O.
add_library(hil_panel_protocol STATIC panel_protocol.cpp)
target_include_directories(hil_panel_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_panel_protocol PUBLIC hil_idl nlohmann_json::nlohmann_json)

# Who may command: the operators file (YAML or JSON), tokens kept as SHA-256 digests.
add_library(hil_panel_operators STATIC operators.cpp)
target_include_directories(hil_panel_operators PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_panel_operators PRIVATE OpenSSL::Crypto yaml-cpp)

# TLS for the servers: a context from PEM files; only loopback is served without it.
add_library(hil_web_tls STATIC tls.cpp)
target_include_directories(hil_web_tls PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_web_tls PUBLIC Boost::headers OpenSSL::SSL OpenSSL::Crypto)

# HTTP (static files) and WebSocket (/ws) on a thread of its own.
add_library(hil_panel_server STATIC panel_server.cpp)
target_include_directories(hil_panel_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_panel_server PUBLIC Boost::headers Threads::Threads nlohmann_json::nlohmann_json
                      hil_panel_operators hil_web_tls PRIVATE hil_panel_protocol hil_clock spdlog::spdlog)

# The Foxglove WebSocket (foxglove.websocket.v1) on a thread of its own: the live view for Foxglove.
add_library(hil_foxglove_server STATIC foxglove_server.cpp)
target_include_directories(hil_foxglove_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_foxglove_server PUBLIC Boost::headers Threads::Threads
                      PRIVATE hil_web_tls nlohmann_json::nlohmann_json spdlog::spdlog)

# The web root hil-monitor serves by default: www/ and uPlot's files (npm ci --prefix rig/web,
# which rig/setup.sh runs) under vendor/, copied into the build tree at every build.
set(HIL_WEB_ROOT ${CMAKE_BINARY_DIR}/rig/web/www CACHE INTERNAL "the panel's web root in the build tree")
set(HIL_UPLOT_DIST ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/uplot/dist)
if(NOT EXISTS ${HIL_UPLOT_DIST}/uPlot.iife.min.js)
  message(WARNING "uPlot is not installed (${HIL_UPLOT_DIST}): the panel will show no charts. "
                  "Run `npm ci --prefix rig/web` and configure again.")
endif()
add_custom_target(hil_panel_www ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/www ${HIL_WEB_ROOT}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${HIL_WEB_ROOT}/vendor
  COMMAND ${CMAKE_COMMAND} -DSRC=${HIL_UPLOT_DIST} -DDST=${HIL_WEB_ROOT}/vendor
          -P ${CMAKE_CURRENT_SOURCE_DIR}/copy_vendor.cmake
  COMMENT "the panel's web root: ${HIL_WEB_ROOT}"
  VERBATIM)
