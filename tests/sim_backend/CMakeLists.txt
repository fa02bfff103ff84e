# ODE simulation backend: unit tests, physics tests, scenes, HAL conformance
set(SIM_TEST_LIBS tactex_sim_core tactex::scenes)
foreach(t sim_params object_model capsule_mesh_collider scene sim_contact sim_world sim_chain)
  tactex_add_test(tactex_${t}_test SOURCES ${t}_test.cpp LIBS ${SIM_TEST_LIBS})
  target_include_directories(tactex_${t}_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
add_dependencies(tactex_sim_world_test tactex_backend_sim)

tactex_add_test(tactex_sim_conformance_test SOURCES sim_conformance_test.cpp LIBS tactex::hal)
target_include_directories(tactex_sim_conformance_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../hal)
add_dependencies(tactex_sim_conformance_test tactex_backend_sim)
