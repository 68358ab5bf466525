# The `coilsim` command-line client: DDS only, never the physics.
add_library(coilsim_client STATIC
  args.cc
  cli.cc
  command_builder.cc
  common_options.cc
  control.cc
  gesture_client.cc
  gesture_file.cc
  json_convert.cc
  live_link.cc
  monitor.cc
  mcap_writer.cc
  mcap_reader.cc
  record.cc
  replay.cc
  export.cc
  names.cc
  send.cc
  terminal.cc
  text_format.cc)
target_include_directories(coilsim_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coilsim_client
  PUBLIC coilsim_idl nlohmann_json::nlohmann_json
  PRIVATE coilsim_version coilsim_warnings Threads::Threads)

add_executable(coilsim main.cc)
target_link_libraries(coilsim PRIVATE coilsim_client coilsim_warnings)
