# Loopback DDS integration tests and tests of the `coilsim` client.
# Each test executable gets a DDS domain of its own (COILSIM_TEST_DOMAIN) and
# each test a session (partition) of its own, so parallel runs do not mix.

add_library(coilsim_dds_test_support STATIC test_samples.cc child_process.cc)
target_include_directories(coilsim_dds_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coilsim_dds_test_support PUBLIC coilsim_idl GTest::gtest PRIVATE coilsim_warnings)

# The second process of the loopback test.
add_executable(coilsim-dds-peer dds_peer_main.cc)
target_link_libraries(coilsim-dds-peer PRIVATE coilsim_dds_test_support coilsim_idl coilsim_warnings)

add_executable(dds_loopback_test dds_loopback_test.cc)
target_link_libraries(dds_loopback_test PRIVATE coilsim_dds_test_support GTest::gtest_main coilsim_warnings)
target_compile_definitions(dds_loopback_test PRIVATE COILSIM_DDS_PEER_PATH="$<TARGET_FILE:coilsim-dds-peer>")
add_dependencies(dds_loopback_test coilsim-dds-peer)
gtest_discover_tests(dds_loopback_test
  TEST_PREFIX "dds."
  PROPERTIES ENVIRONMENT "COILSIM_TEST_DOMAIN=171" TIMEOUT 20 LABELS dds)

add_executable(coilsim_cli_test coilsim_cli_test.cc)
target_link_libraries(coilsim_cli_test PRIVATE coilsim_client coilsim_dds_test_support coilsim_version
                      GTest::gtest_main coilsim_warnings)
target_compile_definitions(coilsim_cli_test PRIVATE COILSIM_CLI_PATH="$<TARGET_FILE:coilsim>")
add_dependencies(coilsim_cli_test coilsim)
gtest_discover_tests(coilsim_cli_test
  TEST_PREFIX "cli."
  PROPERTIES ENVIRONMENT "COILSIM_TEST_DOMAIN=172" TIMEOUT 30 LABELS "dds;cli")

# The live server against loopback clients: one server process per test.
add_executable(live_server_test live_server_test.cc)
target_link_libraries(live_server_test PRIVATE coilsim_dds_test_support nlohmann_json::nlohmann_json
                      GTest::gtest_main coilsim_warnings)
target_compile_definitions(live_server_test PRIVATE COILSIM_SERVER_PATH="$<TARGET_FILE:coilsim-server>"
                           COILSIM_CLI_PATH="$<TARGET_FILE:coilsim>"
                           COILSIM_CASES_DIR="${PROJECT_SOURCE_DIR}/server/cases")
add_dependencies(live_server_test coilsim-server coilsim)
gtest_discover_tests(live_server_test
  TEST_PREFIX "live."
  PROPERTIES ENVIRONMENT "COILSIM_TEST_DOMAIN=173" TIMEOUT 60 LABELS "dds;live")

# MCAP: the writer/reader against the specification, and `coilsim record`
# files read by the official TypeScript reader (@mcap/core from npm; skipped
# when npm cannot reach its registry).
add_executable(mcap_test mcap_test.cc)
target_link_libraries(mcap_test PRIVATE coilsim_client GTest::gtest_main coilsim_warnings)
gtest_discover_tests(mcap_test TEST_PREFIX "mcap.")
add_test(NAME mcap.official_typescript_reader
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mcap_ts/mcap_ts_test.sh $<TARGET_FILE:coilsim-server> $<TARGET_FILE:coilsim>
                 ${PROJECT_SOURCE_DIR}/server/cases ${CMAKE_CURRENT_SOURCE_DIR}/mcap_ts/read_mcap.mjs)
set_tests_properties(mcap.official_typescript_reader PROPERTIES ENVIRONMENT "COILSIM_TEST_DOMAIN=176"
                     SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "dds;mcap")

add_executable(recording_test recording_test.cc)
target_link_libraries(recording_test PRIVATE coilsim_dds_test_support nlohmann_json::nlohmann_json
                      GTest::gtest_main coilsim_warnings)
target_compile_definitions(recording_test PRIVATE COILSIM_SERVER_PATH="$<TARGET_FILE:coilsim-server>"
                           COILSIM_CLI_PATH="$<TARGET_FILE:coilsim>"
                           COILSIM_CASES_DIR="${PROJECT_SOURCE_DIR}/server/cases")
add_dependencies(recording_test coilsim-server coilsim)
gtest_discover_tests(recording_test
  TEST_PREFIX "recording."
  PROPERTIES ENVIRONMENT "COILSIM_TEST_DOMAIN=177" TIMEOUT 90 LABELS "dds;mcap")
# The interactive client in a pty, the gesture client against a live server,
# and the client's gesture reader against the server's.
add_executable(control_tty_test control_tty_test.cc)
target_link_libraries(control_tty_test PRIVATE coilsim_client coilsim_dds_test_support util GTest::gtest_main
                      coilsim_warnings)
target_compile_definitions(control_tty_test PRIVATE COILSIM_SERVER_PATH="$<TARGET_FILE:coilsim-server>"
                           COILSIM_CLI_PATH="$<TARGET_FILE:coilsim>"
                           COILSIM_CASES_DIR="${PROJECT_SOURCE_DIR}/server/cases")
add_dependencies(control_tty_test coilsim-server coilsim)
gtest_discover_tests(control_tty_test
  TEST_PREFIX "control."
  PROPERTIES ENVIRONMENT "COILSIM_TEST_DOMAIN=175" TIMEOUT 60 LABELS "dds;cli")

add_executable(gesture_client_test gesture_client_test.cc)
target_link_libraries(gesture_client_test PRIVATE coilsim_dds_test_support nlohmann_json::nlohmann_json
                      GTest::gtest_main coilsim_warnings)
target_compile_definitions(gesture_client_test PRIVATE COILSIM_SERVER_PATH="$<TARGET_FILE:coilsim-server>"
                           COILSIM_CLI_PATH="$<TARGET_FILE:coilsim>"
                           COILSIM_CASES_DIR="${PROJECT_SOURCE_DIR}/server/cases"
                           COILSIM_GESTURES_DIR="${PROJECT_SOURCE_DIR}/server/gestures")
add_dependencies(gesture_client_test coilsim-server coilsim)
gtest_discover_tests(gesture_client_test
  TEST_PREFIX "gesture."
  PROPERTIES ENVIRONMENT "COILSIM_TEST_DOMAIN=175" TIMEOUT 60 LABELS "dds;cli")

add_executable(gesture_parser_crosscheck_test gesture_parser_crosscheck_test.cc)
target_link_libraries(gesture_parser_crosscheck_test PRIVATE coilsim_client coilsim_server GTest::gtest_main
                      coilsim_warnings)
target_compile_definitions(gesture_parser_crosscheck_test PRIVATE
                           COILSIM_GESTURES_DIR="${PROJECT_SOURCE_DIR}/server/gestures")
gtest_discover_tests(gesture_parser_crosscheck_test TEST_PREFIX "gesture.")
