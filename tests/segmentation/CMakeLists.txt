function(coilsim_segmentation_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE coilsim_segmentation GTest::gtest_main coilsim_warnings)
  target_compile_definitions(${name} PRIVATE COILSIM_SHARED_DIR="${COILSIM_SHARED_DIR}")
  # The prefix lets `ctest -R segment` select exactly these tests.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 TEST_PREFIX "segmentation.")
endfunction()

coilsim_segmentation_test(mesh_check_test)
coilsim_segmentation_test(mesh_io_test)
coilsim_segmentation_test(phantom_mesh_test)
coilsim_segmentation_test(volume_io_test)
coilsim_segmentation_test(region_test)
coilsim_segmentation_test(iso_surface_test)
coilsim_segmentation_test(phantom_volume_test)
coilsim_segmentation_test(active_surface_test)
coilsim_segmentation_test(sac_test)
coilsim_segmentation_test(pipeline_test)

# The command line end to end on a phantom: phantom -> run (seed and neck plane from phantom.json's values).
set(_phantom_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_phantom)
add_test(NAME segmentation.cli_phantom COMMAND coilsim-segment phantom --out ${_phantom_dir} --kind lobulated)
set_tests_properties(segmentation.cli_phantom PROPERTIES FIXTURES_SETUP segment_phantom)
add_test(NAME segmentation.cli_run COMMAND coilsim-segment run --input ${_phantom_dir}/volume.mha
         --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run --seed 0,0,4.236 --neck-point 0,0,2.25 --neck-normal 0,0,1)
set_tests_properties(segmentation.cli_run PROPERTIES FIXTURES_REQUIRED segment_phantom
                     PASS_REGULAR_EXPRESSION "closed, manifold, outward.*sac volume")
add_test(NAME segmentation.cli_run_bad_input COMMAND coilsim-segment run --input ${_phantom_dir}/missing.mha
         --out ${CMAKE_CURRENT_BINARY_DIR}/cli_bad)
set_tests_properties(segmentation.cli_run_bad_input PROPERTIES WILL_FAIL TRUE)
add_test(NAME segmentation.cli_run_three_points COMMAND coilsim-segment run --input ${_phantom_dir}/volume.mha
         --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run3 --seed 0,0,4.236 --neck-p1 1,0,2.25 --neck-p2 0,1,2.25
         --neck-p3 -1,-1,2.25 --iterations 10)
set_tests_properties(segmentation.cli_run_three_points PROPERTIES FIXTURES_REQUIRED segment_phantom
                     PASS_REGULAR_EXPRESSION "sac volume")
