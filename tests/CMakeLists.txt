find_package(GTest REQUIRED)
include(GoogleTest)

# Where the shared reference data lives (tests skip cleanly when it is absent).
set(COILSIM_SHARED_DIR ${CMAKE_SOURCE_DIR}/../shared CACHE PATH "The shared/ folder beside the project")

add_subdirectory(physics)
add_subdirectory(server)
add_subdirectory(dds)
add_subdirectory(bench)
add_subdirectory(segmentation)
add_subdirectory(fclib)
