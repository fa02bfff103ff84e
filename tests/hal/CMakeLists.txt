tactex_add_test(tactex_hal_tests
  SOURCES urdf_test.cpp kinematics_test.cpp plugin_loader_test.cpp stub_conformance_test.cpp stub_backend_test.cpp
          analytic_ground_truth_test.cpp handle_contract_test.cpp resources_test.cpp mesh_file_test.cpp
  LIBS tactex::hal)
target_compile_definitions(tactex_hal_tests PRIVATE TACTEX_TEST_MESH_DIR="${CMAKE_CURRENT_SOURCE_DIR}/meshes")
add_dependencies(tactex_hal_tests tactex_backend_stub tactex_test_plugins)
target_include_directories(tactex_hal_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# deliberately broken plugins for the loader's error cases
set(_bad_dir ${CMAKE_BINARY_DIR}/bad_plugins)
add_library(tactex_backend_nosymbol MODULE bad_plugins/no_symbol.cpp)
add_library(tactex_backend_oldabi MODULE bad_plugins/old_abi.cpp)
target_link_libraries(tactex_backend_oldabi PRIVATE tactex::hal)
set_target_properties(tactex_backend_nosymbol tactex_backend_oldabi PROPERTIES
  PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${_bad_dir})
add_custom_target(tactex_test_plugins DEPENDS tactex_backend_nosymbol tactex_backend_oldabi)
target_compile_definitions(tactex_hal_tests PRIVATE TACTEX_BAD_PLUGIN_DIR="${_bad_dir}")
