function(coilsim_segmentation_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE coilsim_segmentation GTest::gtest_main coilsim_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30)
endfunction()

coilsim_segmentation_test(mesh_check_test)
coilsim_segmentation_test(mesh_io_test)
coilsim_segmentation_test(phantom_mesh_test)
