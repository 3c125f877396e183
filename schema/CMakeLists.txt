# flatc turns every schema into a header in the build tree; generated code is never committed because it
# static_asserts the exact FlatBuffers runtime version it was made for.
file(GLOB TDGR_SCHEMAS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.fbs")
set(TDGR_SCHEMA_OUT "${CMAKE_CURRENT_BINARY_DIR}/generated/schema")
set(TDGR_SCHEMA_HEADERS "")
foreach(fbs IN LISTS TDGR_SCHEMAS)
  get_filename_component(stem "${fbs}" NAME_WE)
  set(header "${TDGR_SCHEMA_OUT}/${stem}_generated.h")
  add_custom_command(
    OUTPUT "${header}"
    COMMAND flatbuffers::flatc --cpp --scoped-enums -o "${TDGR_SCHEMA_OUT}" "${fbs}"
    DEPENDS "${fbs}" flatbuffers::flatc
    COMMENT "flatc ${stem}.fbs"
    VERBATIM)
  list(APPEND TDGR_SCHEMA_HEADERS "${header}")
endforeach()
add_custom_target(tdgr_schema_headers DEPENDS ${TDGR_SCHEMA_HEADERS})

add_library(tdgr_schema INTERFACE)
add_dependencies(tdgr_schema tdgr_schema_headers)
target_include_directories(tdgr_schema INTERFACE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(tdgr_schema INTERFACE flatbuffers::flatbuffers)
