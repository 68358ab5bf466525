# DDS types: idl/*.idl compiled by fastddsgen at build time into the build tree
# (nothing generated is committed), plus the one place where topic names and
# QoS are defined (dds_profile.{h,cc}).
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(COILSIM_IDL_FILES geometry coil_state scene command event metrics)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen/coilsim/msg)
file(MAKE_DIRECTORY ${gen_dir})
set(gen_sources)
foreach(name IN LISTS COILSIM_IDL_FILES)
  set(idl ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
  set(outs ${gen_dir}/${name}.h ${gen_dir}/${name}.cxx
           ${gen_dir}/${name}PubSubTypes.h ${gen_dir}/${name}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outs}
    COMMAND ${FASTDDSGEN} -replace -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl}
    DEPENDS ${idl} ${CMAKE_CURRENT_SOURCE_DIR}/geometry.idl
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND gen_sources ${gen_dir}/${name}.cxx ${gen_dir}/${name}PubSubTypes.cxx)
endforeach()

# The IDL text itself, embedded so that recorders can store it as the schema.
set(idl_text_cc ${CMAKE_CURRENT_BINARY_DIR}/gen/idl_text.cc)
add_custom_command(
  OUTPUT ${idl_text_cc}
  COMMAND ${CMAKE_COMMAND} -DOUT=${idl_text_cc} -DIDL_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          "-DNAMES=${COILSIM_IDL_FILES}" -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_idl.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/embed_idl.cmake
          ${CMAKE_CURRENT_SOURCE_DIR}/geometry.idl ${CMAKE_CURRENT_SOURCE_DIR}/coil_state.idl
          ${CMAKE_CURRENT_SOURCE_DIR}/scene.idl ${CMAKE_CURRENT_SOURCE_DIR}/command.idl
          ${CMAKE_CURRENT_SOURCE_DIR}/event.idl ${CMAKE_CURRENT_SOURCE_DIR}/metrics.idl
  COMMENT "embedding IDL text"
  VERBATIM)

add_library(coilsim_idl STATIC ${gen_sources} ${idl_text_cc} dds_profile.cc dds_node.cc)
target_include_directories(coilsim_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coilsim_idl PUBLIC fastrtps fastcdr)
set_source_files_properties(dds_profile.cc dds_node.cc PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra")
