# Scene library: the paper's scenes as YAML files (no ODE).
add_library(tactex_scenes SHARED src/scene.cpp)
tactex_layer_library(tactex_scenes scenes)
target_link_libraries(tactex_scenes PUBLIC tactex::hal PRIVATE yaml-cpp)
