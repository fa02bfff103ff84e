# tactex_version: the version and git commit of the build, for every
# program's --version and report.json (regenerated at each build; rewritten
# only when the commit changes)
set(TACTEX_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/tactex_version.cpp)
add_custom_target(tactex_version_source
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${TACTEX_VERSION_CPP}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/TactexVersion.cmake
  BYPRODUCTS ${TACTEX_VERSION_CPP}
  COMMENT "tactex version and commit"
  VERBATIM)
add_library(tactex_version STATIC ${TACTEX_VERSION_CPP})
add_dependencies(tactex_version tactex_version_source)
target_include_directories(tactex_version PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/version)
set_target_properties(tactex_version PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(tactex-hal-demo hal_demo.cpp)
target_link_libraries(tactex-hal-demo PRIVATE tactex::hal tactex_version)
add_dependencies(tactex-hal-demo tactex_backend_stub)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.apps.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.apps.cmake)
endif()
