find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search surface)

add_library(tactex_exploration SHARED
  src/types.cpp
  src/params.cpp
  src/param_overrides.cpp
  src/field.cpp
  src/source_model.cpp
  src/normal_estimator.cpp
  src/velocity_decomposition.cpp
  src/coupling.cpp
  src/palm_orientation.cpp
  src/deadlock_detector.cpp
  src/control_core.cpp
  src/naive_strategy.cpp
  src/explorer.cpp
  src/explorer_io.cpp
  src/run.cpp
  src/object_estimate.cpp
  src/evaluation.cpp
  src/cloud_io.cpp
  src/surface.cpp
)
tactex_layer_library(tactex_exploration exploration)
# PCL stays private: only evaluation, cloud_io and surface include it
target_include_directories(tactex_exploration SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(tactex_exploration PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(tactex_exploration
  PUBLIC tactex::hal
  PRIVATE ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES}
          ${PCL_KDTREE_LIBRARIES} ${PCL_SEARCH_LIBRARIES} ${PCL_SURFACE_LIBRARIES})

if(TACTEX_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(tactex_bench_exploration bench/bench_exploration.cpp)
  target_link_libraries(tactex_bench_exploration PRIVATE tactex::exploration benchmark::benchmark)
  target_compile_definitions(tactex_bench_exploration PRIVATE TACTEX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

# tuning / evaluation tool over the scenes library (not installed)
if(TARGET tactex::scenes)
  add_executable(tactex_explore_scene bench/explore_scene.cpp)
  find_package(nlohmann_json 3 REQUIRED)
  target_link_libraries(tactex_explore_scene PRIVATE tactex::exploration tactex::scenes tactex_version
                                              nlohmann_json::nlohmann_json)
endif()
