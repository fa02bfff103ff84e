# Scene library: the paper's scenes as YAML files (no ODE).
add_library(tactex_scenes SHARED src/scene.cpp)
add_library(tactex::scenes ALIAS tactex_scenes)
set_target_properties(tactex_scenes PROPERTIES EXPORT_NAME scenes)
target_include_directories(tactex_scenes PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tactex_scenes PUBLIC tactex::hal PRIVATE yaml-cpp)
target_compile_definitions(tactex_scenes PRIVATE
  TACTEX_SCENE_DIR="${CMAKE_SOURCE_DIR}/models/scenes"
  TACTEX_SCENE_INSTALL_DIR="${TACTEX_MODEL_INSTALL_DIR}/scenes")
install(TARGETS tactex_scenes EXPORT tactexTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
