cmake_minimum_required(VERSION 3.22)
project(tactex VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(${CMAKE_SOURCE_DIR}/cmake/TactexInstall.cmake)
include(${CMAKE_SOURCE_DIR}/cmake/TactexLayer.cmake)

option(TACTEX_BUILD_TESTS "Build the test suite" ON)
option(TACTEX_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(TACTEX_BUILD_DDS "Build the DDS service and apps" ON)

# plugins land beside each other in the build tree so the loader finds them
set(TACTEX_PLUGIN_BUILD_DIR ${CMAKE_BINARY_DIR}/plugins)
# installed: each program, plugin and library has a RUNPATH relative to its
# own file (tactex_install_rpath), plus the directories of dependencies
# outside the system's
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)

add_compile_options(-Wall -Wextra -fno-math-errno)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(hal)

if(EXISTS ${CMAKE_SOURCE_DIR}/sim_backend/CMakeLists.txt)
  add_subdirectory(sim_backend)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/services/exploration/CMakeLists.txt)
  add_subdirectory(services/exploration)
endif()
if(TACTEX_BUILD_DDS AND EXISTS ${CMAKE_SOURCE_DIR}/services/dds/CMakeLists.txt)
  add_subdirectory(idl)
  add_subdirectory(services/dds)
endif()
add_subdirectory(apps)

if(TACTEX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# package config so other projects can find_package(tactex)
install(EXPORT tactexTargets NAMESPACE tactex:: FILE tactexTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tactex)
configure_package_config_file(cmake/tactexConfig.cmake.in
  ${CMAKE_BINARY_DIR}/tactexConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tactex)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/tactexConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/tactexConfig.cmake ${CMAKE_BINARY_DIR}/tactexConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tactex)
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tactex/models)
install(PROGRAMS
  scripts/make_security.sh scripts/generate_hand_urdf.py scripts/hand_urdf_math.py
  scripts/make_telephone_receiver.py
  scripts/tactex_cylinder_regions.py scripts/tactex_experiments.py scripts/tactex_plot.py scripts/tactex_truth.py
  scripts/tactex_sweep.py
  scripts/tactex_pool.py scripts/tactex_netns.py scripts/tactex_pool_bench.py
  scripts/tactex_quality.py scripts/make_shape_set.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/tactex/scripts)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
