add_library(tactex_hal SHARED
  src/status.cpp
  src/param_meta.cpp
  src/object_spec.cpp
  src/mesh_file.cpp
  src/analytic_ground_truth.cpp
  src/urdf_parser.cpp
  src/hand_description.cpp
  src/kinematics.cpp
  src/ik_solve.cpp
  src/plugin_loader.cpp
  src/resources.cpp
  src/hardware_handle.cpp
  src/ik_adapter.cpp
)
tactex_layer_library(tactex_hal hal)
# Assimp reads the user's meshes (src/mesh_file.cpp only)
find_package(assimp REQUIRED)
target_link_libraries(tactex_hal
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model PkgConfig::TINYXML2 assimp::assimp ${CMAKE_DL_LIBS})
# the resource lookup (src/resources.cpp): install directories relative to the
# prefix the library finds itself in; the build and source trees' directories
# only for the build tree's copy of the library (recognised by its directory,
# without symbolic links, so that an installed copy never reads the build tree)
file(REAL_PATH ${CMAKE_CURRENT_BINARY_DIR} _hal_build_dir)
target_compile_definitions(tactex_hal PRIVATE
  TACTEX_HAL_BUILD_DIR="${_hal_build_dir}"
  TACTEX_BUILD_TREE_PLUGIN_DIR="${TACTEX_PLUGIN_BUILD_DIR}"
  TACTEX_BUILD_TREE_SCENE_DIR="${CMAKE_SOURCE_DIR}/models/scenes"
  TACTEX_BUILD_TREE_MODEL_DIR="${CMAKE_SOURCE_DIR}/models"
  TACTEX_BUILD_TREE_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config"
  TACTEX_BUILD_TREE_WORKER_DIR="${CMAKE_BINARY_DIR}/services/dds"
  TACTEX_INSTALL_PREFIX="${CMAKE_INSTALL_PREFIX}"
  TACTEX_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}"
  TACTEX_INSTALL_LIBEXECDIR="${CMAKE_INSTALL_LIBEXECDIR}"
  TACTEX_INSTALL_DATADIR="${CMAKE_INSTALL_DATADIR}")

# stub real-hand backend plugin
add_library(tactex_backend_stub MODULE
  stub/stub_backend.cpp
  stub/stub_options.cpp)
target_link_libraries(tactex_backend_stub PRIVATE tactex::hal yaml-cpp)
set_target_properties(tactex_backend_stub PROPERTIES
  PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${TACTEX_PLUGIN_BUILD_DIR})
install(TARGETS tactex_backend_stub LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tactex)
tactex_install_rpath(tactex_backend_stub ${CMAKE_INSTALL_LIBDIR}/tactex)
