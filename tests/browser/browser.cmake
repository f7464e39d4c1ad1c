# The operator panel against the real rig (label browser). Included from tests/CMakeLists.txt.
#   browser_panel            the dry run for 60 s: headless Chromium loads the panel hil-monitor
#                            serves, unlocks it, is refused a start at 3.0 m/min, starts, holds,
#                            resumes and stops (emergency stop within 200 ms), acknowledges its
#                            alarm; hil-master's log shows only the 4 commands the panel
#                            accepted; the run's report.html draws
#                            (tests/browser/panel_rig.sh, panel_test.mjs)
#   browser_panel_tls        the dry run for 40 s with hil-monitor over TLS (a self-signed certificate,
#                            a client CA and bob's certificate made with openssl) and an operators
#                            file: alice (token), bob (client certificate) and a viewer in three
#                            browser contexts; the viewer's buttons are disabled and its commands,
#                            sent bypassing the page, are refused; hil-master and summary.json see
#                            only alice's start and stop and bob's hold, under their names
#                            (tests/browser/panel_tls_rig.sh, panel_tls_test.mjs)
#   browser_ws_20_clients    20 WebSocket clients watch a dive for 20 s: each gets >= 10 snapshots a
#                            second, monitor.samples_dropped does not grow; hil-monitor's CPU with
#                            and without them in ws_load.json (tests/browser/ws_load.sh, ws_clients.mjs)
# Both need node and `npm ci --prefix tests/js` (playwright-core, ws); browser_panel needs Chromium.
find_program(HIL_NODE_JS node)
find_program(HIL_CHROMIUM chromium)
set(HIL_JS_DIR ${PROJECT_SOURCE_DIR}/tests/js)
if(NOT HIL_NODE_JS)
  set(HIL_NODE_JS node)  # the tests then fail saying so, rather than vanish
endif()
# A missing Chromium stays HIL_CHROMIUM-NOTFOUND: panel_rig.sh then fails naming it.
set(HIL_BROWSER_OUT ${CMAKE_BINARY_DIR}/tests/browser-out)
add_test(NAME browser_panel
         COMMAND ${HIL_LEASE} bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/panel_rig.sh $<TARGET_FILE:hil-rig>
                 ${HIL_BROWSER_OUT}/panel {domain} ${HIL_JS_DIR})
add_test(NAME browser_panel_tls
         COMMAND ${HIL_LEASE} bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/panel_tls_rig.sh $<TARGET_FILE:hil-rig>
                 ${HIL_BROWSER_OUT}/panel_tls {domain} ${HIL_JS_DIR})
add_test(NAME browser_ws_20_clients
         COMMAND ${HIL_LEASE} bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/ws_load.sh $<TARGET_FILE:hil-rig>
                 ${HIL_BROWSER_OUT}/ws {domain} ${HIL_JS_DIR})
set_tests_properties(browser_panel browser_panel_tls browser_ws_20_clients PROPERTIES
                     LABELS browser TIMEOUT 300 RUN_SERIAL TRUE FIXTURES_REQUIRED rig_clean
                     ENVIRONMENT "HIL_NODE_JS=${HIL_NODE_JS};HIL_CHROMIUM=${HIL_CHROMIUM}")

# Bad input of the panel's options: exit 2 and one line naming the option and the value.
hil_bad_input(panel_bad_port "--http-port;70000" $<TARGET_FILE:hil-monitor> --http-port 70000 --domain 189)
hil_bad_input(panel_bad_address "--http-address;not-an-ip;is not an IP address"
              $<TARGET_FILE:hil-monitor> --http-address not-an-ip --http-port 0 --domain 189)
hil_bad_input(panel_missing_web_root "--web-root;/nonexistent/www" $<TARGET_FILE:hil-monitor> --web-root /nonexistent/www
              --domain 189)
hil_bad_input(panel_web_root_without_index "--web-root;has no index.html"
              $<TARGET_FILE:hil-monitor> --web-root ${CMAKE_CURRENT_SOURCE_DIR}/browser --http-port 0 --domain 189)
hil_bad_input(panel_bad_update_rate "--panel-update-hz;500" $<TARGET_FILE:hil-monitor> --panel-update-hz 500 --domain 189)
# Only the loopback without TLS; an operators file or a certificate that cannot be used.
hil_bad_input(panel_insecure_address "--http-address;'0.0.0.0' is not a loopback address;--tls-cert FILE --tls-key FILE"
              $<TARGET_FILE:hil-monitor> --http-address 0.0.0.0 --http-port 0 --domain 189)
hil_bad_input(panel_foxglove_insecure_address "--foxglove-address;'0.0.0.0' is not a loopback address;has no TLS"
              $<TARGET_FILE:hil-monitor> --foxglove-address 0.0.0.0 --http-port 0 --domain 189)
hil_bad_input(panel_bad_operators
              "--operators;operators_short_token.yaml: operators.bob.token: a token of 5 bytes;expected 16 to 128 bytes"
              $<TARGET_FILE:hil-monitor> --operators ${CMAKE_CURRENT_SOURCE_DIR}/browser/bad/operators_short_token.yaml
              --http-port 0 --domain 189)
hil_bad_input(panel_tls_key_without_cert "--tls-cert;missing;no certificate for the key"
              $<TARGET_FILE:hil-monitor> --tls-key ${CMAKE_CURRENT_SOURCE_DIR}/browser/bad/operators_short_token.yaml
              --http-port 0 --domain 189)
hil_bad_input(panel_tls_bad_cert "--tls-cert;operators_short_token.yaml' is not a PEM certificate"
              $<TARGET_FILE:hil-monitor> --tls-cert ${CMAKE_CURRENT_SOURCE_DIR}/browser/bad/operators_short_token.yaml
              --tls-key ${CMAKE_CURRENT_SOURCE_DIR}/browser/bad/operators_short_token.yaml --http-port 0 --domain 189)
hil_bad_input(panel_client_ca_without_tls "--tls-client-ca;clients' certificates need TLS"
              $<TARGET_FILE:hil-monitor> --tls-client-ca ${CMAKE_CURRENT_SOURCE_DIR}/browser/bad/operators_short_token.yaml
              --http-port 0 --domain 189)
hil_bad_input(panel_token_too_long "--token;a token of 129 bytes;expected 1 to 128 bytes"
              $<TARGET_FILE:hil-monitor> --token xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx
              --http-port 0 --domain 189)
