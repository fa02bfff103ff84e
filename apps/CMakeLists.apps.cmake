# DDS apps (issue 5): tactex-server, the tactex client CLI, tactex_bench_dds.
if(TARGET tactex_dds)
  find_package(CLI11 CONFIG QUIET)
  find_package(nlohmann_json 3 REQUIRED)

  add_executable(tactex-server ${CMAKE_CURRENT_SOURCE_DIR}/tactex_server.cpp)
  find_package(spdlog REQUIRED)
  target_link_libraries(tactex-server PRIVATE tactex::dds tactex_version spdlog::spdlog Threads::Threads)

  add_executable(tactex
    ${CMAKE_CURRENT_SOURCE_DIR}/tactex_cli.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/tactex_cli_outputs.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/tactex_cli_goal.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/tactex_cli_params.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/tactex_cli_progress.cpp)
  target_link_libraries(tactex PRIVATE tactex::dds tactex::scenes tactex_version nlohmann_json::nlohmann_json yaml-cpp
                                     Threads::Threads)
  # `tactex params --backend-params sim` lists the sim options (header only: no ODE linked)
  if(TARGET tactex_sim_core)
    target_include_directories(tactex PRIVATE ${CMAKE_SOURCE_DIR}/sim_backend/src)
    target_compile_definitions(tactex PRIVATE TACTEX_HAVE_SIM_PARAMS=1)
  endif()

  # the apps load plugins by name: build them along
  foreach(plugin tactex_backend_stub tactex_backend_sim tactex-goal-worker)
    if(TARGET ${plugin})
      add_dependencies(tactex-server ${plugin})
      add_dependencies(tactex ${plugin})
    endif()
  endforeach()
  install(TARGETS tactex-server tactex RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # the named parameter sets of `tactex explore --preset`
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/config/presets DESTINATION ${CMAKE_INSTALL_DATADIR}/tactex/config)
  foreach(app tactex-server tactex)
    tactex_install_rpath(${app} ${CMAKE_INSTALL_BINDIR})
  endforeach()

  if(TACTEX_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tactex_bench_dds.cpp)
    add_executable(tactex_bench_dds ${CMAKE_CURRENT_SOURCE_DIR}/tactex_bench_dds.cpp)
    target_link_libraries(tactex_bench_dds PRIVATE tactex::dds tactex::idl tactex::ros2_idl Threads::Threads)
    target_include_directories(tactex_bench_dds PRIVATE ${CMAKE_SOURCE_DIR}/services/dds/src)
    add_executable(tactex_bench_throughput ${CMAKE_CURRENT_SOURCE_DIR}/tactex_bench_throughput.cpp)
    target_link_libraries(tactex_bench_throughput PRIVATE tactex::dds tactex::scenes Threads::Threads)
    foreach(dep tactex_backend_stub tactex_backend_sim tactex-goal-worker)
      if(TARGET ${dep})
        add_dependencies(tactex_bench_throughput ${dep})
      endif()
    endforeach()
  endif()
endif()
