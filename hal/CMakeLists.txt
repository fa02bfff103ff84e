add_library(tactex_hal SHARED
  src/status.cpp
  src/param_meta.cpp
  src/object_spec.cpp
  src/analytic_ground_truth.cpp
  src/urdf_parser.cpp
  src/hand_description.cpp
  src/kinematics.cpp
  src/ik_solve.cpp
  src/plugin_loader.cpp
  src/hardware_handle.cpp
  src/ik_adapter.cpp
)
tactex_layer_library(tactex_hal hal)
target_link_libraries(tactex_hal
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model PkgConfig::TINYXML2 ${CMAKE_DL_LIBS})
target_compile_definitions(tactex_hal PRIVATE
  TACTEX_PLUGIN_BUILD_DIR="${TACTEX_PLUGIN_BUILD_DIR}"
  TACTEX_PLUGIN_INSTALL_DIR="${TACTEX_PLUGIN_INSTALL_DIR}")

# stub real-hand backend plugin
add_library(tactex_backend_stub MODULE
  stub/stub_backend.cpp
  stub/stub_options.cpp)
target_link_libraries(tactex_backend_stub PRIVATE tactex::hal yaml-cpp)
set_target_properties(tactex_backend_stub PROPERTIES
  PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${TACTEX_PLUGIN_BUILD_DIR})
install(TARGETS tactex_backend_stub LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tactex)
