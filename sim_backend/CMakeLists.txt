# ODE simulation backend plugin ("sim") and the scene library.
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(PCL 1.13 REQUIRED COMPONENTS common io)

add_subdirectory(scenes)

# PCL is confined to the mesh loader (other mesh formats: hal::ReadMeshFile, Assimp)
add_library(tactex_sim_mesh_io OBJECT src/mesh_loader.cpp)
target_include_directories(tactex_sim_mesh_io PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(tactex_sim_mesh_io PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(tactex_sim_mesh_io PRIVATE Eigen3::Eigen tactex::hal)
set_target_properties(tactex_sim_mesh_io PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# the simulation itself; a static library so tests and benchmarks reach the
# world directly, linked whole into the plugin
add_library(tactex_sim_core STATIC
  src/ode_context.cpp
  src/sim_params.cpp
  src/object_model.cpp
  src/capsule_mesh_collider.cpp
  src/actuators.cpp
  src/sim_world.cpp
  src/sim_world_build.cpp
  src/sim_world_object.cpp
  src/sim_world_state.cpp
  src/pad_sensor_model.cpp
  src/sim_backend.cpp
  $<TARGET_OBJECTS:tactex_sim_mesh_io>)
target_include_directories(tactex_sim_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_link_libraries(tactex_sim_core
  PUBLIC tactex::hal PkgConfig::ODE
  PRIVATE yaml-cpp ${PCL_LIBRARIES})
set_target_properties(tactex_sim_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

add_library(tactex_backend_sim MODULE src/plugin.cpp)
target_link_libraries(tactex_backend_sim PRIVATE tactex_sim_core)
target_link_options(tactex_backend_sim PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
set_target_properties(tactex_backend_sim PROPERTIES
  PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${TACTEX_PLUGIN_BUILD_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
install(TARGETS tactex_backend_sim LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tactex)
tactex_install_rpath(tactex_backend_sim ${CMAKE_INSTALL_LIBDIR}/tactex)

if(TACTEX_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(tactex_bench_sim bench/sim_step_bench.cpp)
  target_link_libraries(tactex_bench_sim PRIVATE tactex_sim_core tactex::scenes benchmark::benchmark)
  target_compile_definitions(tactex_bench_sim PRIVATE TACTEX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
