# Coil mechanics and contacts. Depends on Eigen (and FCL for contacts) only:
# no DDS, no threads; the clock is read only for the step's stage timings (profiling).
add_library(coilsim_physics STATIC
  rotation.cc
  rest_shape.cc
  coil_model.cc
  beam_element.cc
  chain_assembly.cc
  block_tridiagonal.cc
  catheter.cc
  statics.cc
  sim.cc
  free_motion.cc
  step.cc
  shape_compare.cc
  contact_solver.cc
  geometry.cc
  wall.cc
  wall_grid.cc
  segment_broadphase.cc
  wall_proximity.cc
  collision.cc
  contact_compliance.cc
  contact_response.cc
  metrics.cc
  fluoro_view.cc)
target_include_directories(coilsim_physics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
find_package(fcl REQUIRED)
target_link_libraries(coilsim_physics PUBLIC Eigen3::Eigen PRIVATE fcl coilsim_warnings)
# No fused multiply-add contraction, whatever the compiler's default (GCC's
# is already off under -std=c++17, Clang's is not): the solver's column
# updates are built twice (contact_solver.cc) and must give the same bits in
# both builds, and a build for a target with FMA (-march=native) the same as
# one without.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(coilsim_physics PRIVATE -ffp-contract=off)
endif()
