# Wire types: fastddsgen generates C++ into the build tree at build time.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(TACTEX_IDL ${CMAKE_CURRENT_SOURCE_DIR}/tactex_msgs.idl)
set(TACTEX_IDL_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(TACTEX_IDL_SOURCES
  ${TACTEX_IDL_OUT}/tactex_msgs.cxx
  ${TACTEX_IDL_OUT}/tactex_msgsPubSubTypes.cxx)
set(TACTEX_IDL_HEADERS
  ${TACTEX_IDL_OUT}/tactex_msgs.h
  ${TACTEX_IDL_OUT}/tactex_msgsPubSubTypes.h)

add_custom_command(
  OUTPUT ${TACTEX_IDL_SOURCES} ${TACTEX_IDL_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${TACTEX_IDL_OUT}
  COMMAND ${FASTDDSGEN} -replace -d ${TACTEX_IDL_OUT} ${TACTEX_IDL}
  DEPENDS ${TACTEX_IDL}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "fastddsgen tactex_msgs.idl"
  VERBATIM)

# static and private to services/dds and apps: the algorithm never sees these
add_library(tactex_idl STATIC ${TACTEX_IDL_SOURCES})
add_library(tactex::idl ALIAS tactex_idl)
target_include_directories(tactex_idl SYSTEM PUBLIC $<BUILD_INTERFACE:${TACTEX_IDL_OUT}>)
target_compile_options(tactex_idl PRIVATE -w)
target_link_libraries(tactex_idl PUBLIC fastrtps fastcdr)

# the wire types for clients of other programs and vendors (docs/PROTOCOL.md)
install(FILES ${TACTEX_IDL} DESTINATION ${CMAKE_INSTALL_DATADIR}/tactex/idl)
