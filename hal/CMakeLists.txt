add_library(tactex_hal SHARED
  src/status.cpp
  src/object_spec.cpp
  src/urdf_parser.cpp
  src/hand_description.cpp
  src/kinematics.cpp
  src/ik_solve.cpp
  src/plugin_loader.cpp
  src/hardware_handle.cpp
  src/ik_adapter.cpp
)
add_library(tactex::hal ALIAS tactex_hal)
set_target_properties(tactex_hal PROPERTIES OUTPUT_NAME tactex_hal EXPORT_NAME hal)
target_include_directories(tactex_hal PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tactex_hal
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model PkgConfig::TINYXML2 ${CMAKE_DL_LIBS})
target_compile_definitions(tactex_hal PRIVATE
  TACTEX_PLUGIN_BUILD_DIR="${TACTEX_PLUGIN_BUILD_DIR}"
  TACTEX_PLUGIN_INSTALL_DIR="${TACTEX_PLUGIN_INSTALL_DIR}")
install(TARGETS tactex_hal EXPORT tactexTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# stub real-hand backend plugin
add_library(tactex_backend_stub MODULE
  stub/stub_backend.cpp
  stub/stub_options.cpp)
target_link_libraries(tactex_backend_stub PRIVATE tactex::hal yaml-cpp)
set_target_properties(tactex_backend_stub PROPERTIES
  PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${TACTEX_PLUGIN_BUILD_DIR})
install(TARGETS tactex_backend_stub LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tactex)
