find_package(benchmark REQUIRED)
add_executable(coilsim_bench physics_bench.cc)
target_link_libraries(coilsim_bench PRIVATE coilsim_physics benchmark::benchmark coilsim_warnings)

# Step time against active contacts in the sphere case (slow to set up: it
# deploys the coil first; `make bench` only).
add_executable(coilsim_contact_bench contact_bench.cc)
target_link_libraries(coilsim_contact_bench PRIVATE coilsim_server benchmark::benchmark coilsim_warnings)
