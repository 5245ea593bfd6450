# DDS types: fastddsgen generates C++ into the build tree at build time.
set(MAGLEV_IDL_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/maglev_common.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/maglev_bogie.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/maglev_maggy.idl
)
set(MAGLEV_IDL_FILES ${MAGLEV_IDL_FILES} PARENT_SCOPE)
set(gen_dir ${CMAKE_BINARY_DIR}/generated/idl)
file(MAKE_DIRECTORY ${gen_dir})

set(gen_sources)
foreach(idl ${MAGLEV_IDL_FILES})
  get_filename_component(stem ${idl} NAME_WE)
  list(APPEND gen_sources ${gen_dir}/${stem}.cxx ${gen_dir}/${stem}PubSubTypes.cxx)
endforeach()

find_program(FASTDDSGEN fastddsgen REQUIRED)
add_custom_command(
  OUTPUT ${gen_sources}
  COMMAND ${FASTDDSGEN} -replace -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${MAGLEV_IDL_FILES}
  DEPENDS ${MAGLEV_IDL_FILES}
  COMMENT "fastddsgen: generating DDS types"
  VERBATIM)

add_library(maglev_idl STATIC ${gen_sources})
target_include_directories(maglev_idl SYSTEM PUBLIC ${gen_dir})
target_link_libraries(maglev_idl PUBLIC fastcdr fastrtps)
set_target_properties(maglev_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(maglev_idl PRIVATE -w)

# Scenario schema (Protobuf, read in text format).
protobuf_generate_cpp(SCENARIO_PROTO_SRCS SCENARIO_PROTO_HDRS scenario.proto)
add_library(maglev_scenario_proto STATIC ${SCENARIO_PROTO_SRCS})
target_include_directories(maglev_scenario_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(maglev_scenario_proto PUBLIC protobuf::libprotobuf)
target_compile_options(maglev_scenario_proto PRIVATE -w)

# The IDL text is embedded in the build so recordings can store it as their schema.
set(MAGLEV_IDL_DIR ${CMAKE_CURRENT_SOURCE_DIR} PARENT_SCOPE)
