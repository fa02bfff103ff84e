# end-to-end tests of the command-line programs (the client exists only with
# the DDS service: -DTACTEX_BUILD_DDS=OFF builds the core and the sim without it)
if(NOT TARGET tactex)
  return()
endif()
set(_tactex $<TARGET_FILE:tactex>)
add_test(NAME apps.scenes_lists_the_paper_scenes COMMAND ${_tactex} scenes)
set_tests_properties(apps.scenes_lists_the_paper_scenes PROPERTIES
  PASS_REGULAR_EXPRESSION "sphere_r50_close.*\n.*" )
add_test(NAME apps.explore_rejects_a_negative_radius
  COMMAND ${_tactex} explore --local --object sphere --radius -0.01 --out ${CMAKE_BINARY_DIR}/bad_radius)
set_tests_properties(apps.explore_rejects_a_negative_radius PROPERTIES
  PASS_REGULAR_EXPRESSION "object.radius = -0.010* is outside the allowed range")
add_test(NAME apps.explore_rejects_an_unknown_parameter
  COMMAND ${_tactex} explore --local --backend stub --scene sphere_r50_close --param field.warp=1 --out ${CMAKE_BINARY_DIR}/bad_param)
set_tests_properties(apps.explore_rejects_an_unknown_parameter PROPERTIES
  PASS_REGULAR_EXPRESSION "field.warp")
# the command line's edges: --out before the run, --force, report.json's keys,
# scene suggestions, --param errors, --version everywhere, exit statuses
add_test(NAME apps.cli_edges
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_edges_test.py ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/cli_edges)
set_tests_properties(apps.cli_edges PROPERTIES TIMEOUT 300)
add_test(NAME apps.params_lists_every_parameter
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/params_listing_test.py ${_tactex})
# what a user reads: the exit status, every output file, report.json's fields
set(_report_test /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/explore_report_test.py ${_tactex})
add_test(NAME apps.explore_stub_writes_every_output
  COMMAND ${_report_test} ${CMAKE_BINARY_DIR}/stub_run --steps 200
          -- --local --backend stub --scene sphere_r50_close --steps 200)
set_tests_properties(apps.explore_stub_writes_every_output PROPERTIES TIMEOUT 300)
# a user's own mesh: an STL in millimetres, outside every shipped folder, from the CLI in one command
if(TARGET tactex_backend_sim)
  add_test(NAME apps.explore_an_stl_in_millimetres
    COMMAND ${_report_test} ${CMAKE_BINARY_DIR}/stl_mm --steps 600
            -- --local --backend sim --object mesh --mesh ${CMAKE_SOURCE_DIR}/tests/hal/meshes/cube_mm.stl
               --mesh-units mm --pose 0.40,0,0.27,0,0,45 --rpy-deg --steps 600)
  set_tests_properties(apps.explore_an_stl_in_millimetres PROPERTIES TIMEOUT 300)
endif()
# a run that ends before the first contact still writes valid, empty cloud files
add_test(NAME apps.explore_without_contacts_writes_empty_clouds
  COMMAND ${_report_test} ${CMAKE_BINARY_DIR}/stub_no_contacts --steps 1 --no-contacts
          -- --local --backend stub --backend-options "{time_scale: 0}" --scene sphere_r50_close --steps 1)
# a surface from the cloud (Poisson), within 2 mm of the stub's sphere on average
add_test(NAME apps.mesh_of_an_explored_sphere
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mesh_test.py ${_tactex} ${CMAKE_BINARY_DIR}/mesh_sphere)
set_tests_properties(apps.mesh_of_an_explored_sphere PROPERTIES TIMEOUT 300)
# exploration parameters from a YAML file (nested, arrays, bools and enums by name)
add_test(NAME apps.explore_reads_a_params_file
  COMMAND ${_report_test} ${CMAKE_BINARY_DIR}/stub_params_file --steps 100
          --param strategy=naive --param coupling.k[1]=0.5 --param palm.enabled=False --param naive.seed=7
          -- --local --backend stub --scene sphere_r50_close --steps 100
             --params-file ${CMAKE_CURRENT_SOURCE_DIR}/params_file.yaml)
set_tests_properties(apps.explore_reads_a_params_file PROPERTIES TIMEOUT 300)
add_test(NAME apps.explore_rejects_an_unknown_parameter_in_a_params_file
  COMMAND ${_tactex} explore --local --backend stub --scene sphere_r50_close
          --params-file ${CMAKE_CURRENT_SOURCE_DIR}/params_file_bad.yaml --out ${CMAKE_BINARY_DIR}/bad_params_file)
set_tests_properties(apps.explore_rejects_an_unknown_parameter_in_a_params_file PROPERTIES
  PASS_REGULAR_EXPRESSION "unknown parameter field.warp")
# the stub unpaced through --backend-options: its full run covers its virtual
# sphere (0.962 measured)
# the shipped presets: paper differs from tactex (the defaults) in exactly the departures
add_test(NAME apps.presets_parse_and_differ_in_the_departures
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/presets_test.py ${CMAKE_SOURCE_DIR} ${_tactex})
# the paper's method through the CLI, the preset found on the config path, --param on top
add_test(NAME apps.explore_stub_runs_the_paper_preset
  COMMAND ${_report_test} ${CMAKE_BINARY_DIR}/stub_paper_preset --steps 300
          --param field.softening=0.0 --param velocity.clamp_speed=False --param deadlock.warmup_steps=0
          --param field.grid_spacing=0.05 --param field.d_min=0.015
          -- --local --backend stub --backend-options "{time_scale: 0}" --scene sphere_r50_close --preset paper
             --param field.d_min=0.015 --steps 300)
set_tests_properties(apps.explore_stub_runs_the_paper_preset PROPERTIES TIMEOUT 300)
add_test(NAME apps.explore_stub_unpaced_reports_its_coverage
  COMMAND ${_report_test} ${CMAKE_BINARY_DIR}/stub_unpaced --steps 2500 --min-coverage 0.9
          -- --local --backend stub --backend-options "{time_scale: 0}" --scene sphere_r50_close)
set_tests_properties(apps.explore_stub_unpaced_reports_its_coverage PROPERTIES TIMEOUT 120)
add_test(NAME apps.explore_rejects_bad_backend_options
  COMMAND ${_tactex} explore --local --backend stub --backend-options "{time_scale: -1}" --scene sphere_r50_close
          --quiet --out ${CMAKE_BINARY_DIR}/bad_backend_options)
set_tests_properties(apps.explore_rejects_bad_backend_options PROPERTIES
  PASS_REGULAR_EXPRESSION "time_scale' = -1.0* outside \\[0, 100\\]")
# scripts/tactex_plot.py on a run: every figure a PNG, the coverage curve ending at report.json's
# coverage_5mm, --force clearing the figures (sim: 800 steps, 0.36 measured; the stub unpaced: 0.946)
set(_plot_test /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_figures_test.py ${_tactex} ${CMAKE_SOURCE_DIR})
if(TARGET tactex_backend_sim)
  add_test(NAME apps.plot_figures_of_a_sim_run COMMAND ${_plot_test} ${CMAKE_BINARY_DIR}/plot_sim sim 800)
  set_tests_properties(apps.plot_figures_of_a_sim_run PROPERTIES TIMEOUT 180)
endif()
add_test(NAME apps.plot_figures_of_a_stub_run
  COMMAND ${_plot_test} ${CMAKE_BINARY_DIR}/plot_stub stub 2500 --backend-options "{time_scale: 0}")
set_tests_properties(apps.plot_figures_of_a_stub_run PROPERTIES TIMEOUT 180)
add_test(NAME apps.experiments_smoke
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments_smoke_test.py ${CMAKE_SOURCE_DIR} ${_tactex})
set_tests_properties(apps.experiments_smoke PROPERTIES TIMEOUT 600)

# DDS traffic of every test stays on this host (UDP on 127.0.0.1, shared memory)
get_property(_apps_tests DIRECTORY PROPERTY TESTS)
set_property(TEST ${_apps_tests} APPEND PROPERTY ENVIRONMENT TACTEX_DDS_LOCALHOST=1)
