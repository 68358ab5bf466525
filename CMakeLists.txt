cmake_minimum_required(VERSION 3.22)
project(coilsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(COILSIM_BUILD_TESTS "Build the tests and benchmarks" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Threads REQUIRED)

# Warnings for our own code only (generated DDS code is compiled without them).
add_library(coilsim_warnings INTERFACE)
target_compile_options(coilsim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/coilsim/version.h @ONLY)
add_library(coilsim_version INTERFACE)
target_include_directories(coilsim_version INTERFACE ${CMAKE_BINARY_DIR}/generated)

add_subdirectory(idl)
add_subdirectory(physics)
add_subdirectory(segmentation)
add_subdirectory(server)
add_subdirectory(client_cli)

if(COILSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
