add_executable(batch_test batch_test.cc)
target_link_libraries(batch_test PRIVATE coilsim_server GTest::gtest_main coilsim_warnings)
gtest_discover_tests(batch_test DISCOVERY_TIMEOUT 30)

add_executable(command_gate_test command_gate_test.cc session_log_test.cc)
target_link_libraries(command_gate_test PRIVATE coilsim_server GTest::gtest_main coilsim_warnings)
gtest_discover_tests(command_gate_test DISCOVERY_TIMEOUT 30)

# The command-line contract of coilsim-server and coilsim-segment.
add_test(NAME cli.server_help COMMAND coilsim-server --help)
set_tests_properties(cli.server_help PROPERTIES PASS_REGULAR_EXPRESSION "--batch")
add_test(NAME cli.server_bad_argument COMMAND coilsim-server --bogus)
set_tests_properties(cli.server_bad_argument PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.server_missing_case COMMAND coilsim-server --batch --case /nonexistent.json --result /tmp/x.json)
set_tests_properties(cli.server_missing_case PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.segment_help COMMAND coilsim-segment --help)
set_tests_properties(cli.segment_help PROPERTIES PASS_REGULAR_EXPRESSION "active-surface")
add_test(NAME cli.segment_bad_argument COMMAND coilsim-segment --bogus)
set_tests_properties(cli.segment_bad_argument PROPERTIES WILL_FAIL TRUE)
