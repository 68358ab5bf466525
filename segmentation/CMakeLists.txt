# Angiography volume -> wall mesh (issue 5). No DDS.
add_library(coilsim_segmentation STATIC segmentation.cc)
target_include_directories(coilsim_segmentation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(coilsim_segmentation PUBLIC Eigen3::Eigen PRIVATE coilsim_warnings)

add_executable(coilsim-segment coilsim_segment_main.cc)
target_link_libraries(coilsim-segment PRIVATE coilsim_segmentation coilsim_version coilsim_warnings)
