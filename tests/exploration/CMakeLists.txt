tactex_add_test(tactex_exploration_unit_tests
  SOURCES field_test.cpp math_test.cpp cloud_io_test.cpp cloud_eval_test.cpp params_test.cpp paper_test.cpp
  LIBS tactex::exploration)
if(TARGET tactex::scenes)
  tactex_add_test(tactex_exploration_scene_tests SOURCES paper_grid_test.cpp LIBS tactex::exploration tactex::scenes)
endif()

tactex_add_test(tactex_exploration_integration_tests
  SOURCES explorer_test.cpp run_test.cpp
  LIBS tactex::exploration
  TIMEOUT 600)
add_dependencies(tactex_exploration_integration_tests tactex_backend_stub)
if(TARGET tactex_backend_sim)
  add_dependencies(tactex_exploration_integration_tests tactex_backend_sim)
endif()
