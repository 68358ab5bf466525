find_package(benchmark REQUIRED)
add_executable(coilsim_bench physics_bench.cc)
target_link_libraries(coilsim_bench PRIVATE coilsim_physics benchmark::benchmark coilsim_warnings)

# Step time against active contacts in the sphere case (slow to set up: it
# deploys the coil first; `make bench` only).
add_executable(coilsim_contact_bench contact_bench.cc)
target_link_libraries(coilsim_contact_bench PRIVATE coilsim_server benchmark::benchmark coilsim_warnings)

# The live server: loop rate with 0 and 10 state subscribers, deadman latency
# (starts its own server on loopback domain 174; `make bench` only).
add_executable(coilsim_live_bench live_bench.cc)
target_link_libraries(coilsim_live_bench PRIVATE coilsim_dds_test_support nlohmann_json::nlohmann_json coilsim_warnings)
target_compile_definitions(coilsim_live_bench PRIVATE COILSIM_SERVER_PATH="$<TARGET_FILE:coilsim-server>"
                           COILSIM_CLI_PATH="$<TARGET_FILE:coilsim>"
                           COILSIM_CASES_DIR="${PROJECT_SOURCE_DIR}/server/cases")
add_dependencies(coilsim_live_bench coilsim-server coilsim)

# Segmentation of the 256^3 aneurism.vti, end to end and per stage (`make bench` only).
add_executable(coilsim_segment_bench segment_bench.cc)
target_link_libraries(coilsim_segment_bench PRIVATE coilsim_segmentation coilsim_warnings)
target_compile_definitions(coilsim_segment_bench PRIVATE COILSIM_SHARED_DIR="${COILSIM_SHARED_DIR}")

# A profiling tool: deploy a case to a length, then time steps (see its header).
add_executable(coilsim_step_profile step_profile.cc)
target_link_libraries(coilsim_step_profile PRIVATE coilsim_server coilsim_warnings)

# The report's verdicts on the Benchmarks targets, on synthetic bench
# directories whose answers are known (scripts/bench_report.py).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME bench.report_verdicts
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/bench_report_test.py ${PROJECT_SOURCE_DIR})
endif()
