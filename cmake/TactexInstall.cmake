# tactex_install_rpath(TARGET DESTINATION): the installed TARGET, put in
# DESTINATION (relative to the prefix), finds the tactex libraries in
# CMAKE_INSTALL_LIBDIR through a RUNPATH relative to its own file ($ORIGIN),
# so that an install to any prefix, also one moved after installing, runs.
function(tactex_install_rpath target destination)
  file(RELATIVE_PATH rel ${CMAKE_INSTALL_PREFIX}/${destination} ${CMAKE_INSTALL_FULL_LIBDIR})
  string(REGEX REPLACE "/$" "" rel "${rel}")
  if(rel STREQUAL "")
    set_property(TARGET ${target} PROPERTY INSTALL_RPATH "$ORIGIN")
  else()
    set_property(TARGET ${target} PROPERTY INSTALL_RPATH "$ORIGIN/${rel}")
  endif()
endfunction()
