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
