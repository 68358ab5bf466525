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
