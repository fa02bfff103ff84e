# tactex_layer_library(TARGET NAME): the parts every layer library shares —
# the tactex::NAME alias and export name, the public include/ directory (build
# and install trees), and its installation into the tactexTargets export set.
# A shared library gets the SONAME libNAME.so.MAJOR.MINOR (the ABI may change
# with each minor version before 1.0, as tactexConfigVersion's SameMinorVersion
# says) and finds the other tactex libraries beside it.
function(tactex_layer_library target name)
  add_library(tactex::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "SHARED_LIBRARY")
    set_target_properties(${target} PROPERTIES
      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
    tactex_install_rpath(${target} ${CMAKE_INSTALL_LIBDIR})
  endif()
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  install(TARGETS ${target} EXPORT tactexTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
