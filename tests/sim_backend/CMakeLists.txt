# ODE simulation backend: unit tests, physics tests, scenes
set(SIM_TEST_LIBS tactex_sim_core tactex::scenes)
foreach(t sim_params object_model scene sim_contact sim_world)
  tactex_add_test(tactex_${t}_test SOURCES ${t}_test.cpp LIBS ${SIM_TEST_LIBS})
  target_include_directories(tactex_${t}_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
