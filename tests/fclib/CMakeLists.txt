# FCLIB problems (Debian's libfclib-dev, HDF5): the coilsim-fclib command and
# the solver's test on the shared FCLIB problems. Skipped when libfclib is absent.
# Not fclib's own CMake package: it runs FindHDF5, which needs the C language
# this project does not enable. libfclib links the serial HDF5, so use that one
# (pkg-config's plain "hdf5" is the OpenMPI build on Debian).
find_path(COILSIM_FCLIB_INCLUDE_DIR fclib.h)
find_library(COILSIM_FCLIB_LIBRARY fclib)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(COILSIM_HDF5_SERIAL QUIET IMPORTED_TARGET hdf5-serial)
endif()
if(NOT COILSIM_FCLIB_INCLUDE_DIR OR NOT COILSIM_FCLIB_LIBRARY OR NOT COILSIM_HDF5_SERIAL_FOUND)
  message(STATUS "libfclib or serial HDF5 not found: coilsim-fclib and fclib_test are not built")
  return()
endif()
add_library(coilsim_fclib_lib INTERFACE)
target_include_directories(coilsim_fclib_lib SYSTEM INTERFACE ${COILSIM_FCLIB_INCLUDE_DIR})
target_link_libraries(coilsim_fclib_lib INTERFACE ${COILSIM_FCLIB_LIBRARY} PkgConfig::COILSIM_HDF5_SERIAL)

# Reader (libfclib + HDF5 checks) shared by the command and the test.
add_library(coilsim_fclib_problem STATIC fclib_problem.cc)
target_link_libraries(coilsim_fclib_problem PUBLIC coilsim_physics PRIVATE coilsim_fclib_lib coilsim_warnings)

add_executable(coilsim-fclib coilsim_fclib_main.cc)
target_link_libraries(coilsim-fclib PRIVATE coilsim_fclib_problem coilsim_physics nlohmann_json::nlohmann_json
                      coilsim_fclib_lib coilsim_warnings)

add_executable(fclib_test fclib_test.cc)
# coilsim_fclib_lib also brings HDF5 (the test writes a non-FCLIB HDF5 file).
target_link_libraries(fclib_test PRIVATE coilsim_fclib_problem coilsim_physics coilsim_fclib_lib GTest::gtest_main
                      coilsim_warnings)
target_compile_definitions(fclib_test PRIVATE COILSIM_FCLIB_DIR="${COILSIM_SHARED_DIR}/data/fclib"
                           COILSIM_FCLIB_CLI="$<TARGET_FILE:coilsim-fclib>")
add_dependencies(fclib_test coilsim-fclib)
gtest_discover_tests(fclib_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 600)
