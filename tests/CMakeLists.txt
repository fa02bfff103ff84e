find_package(GTest REQUIRED)
include(GoogleTest)

# tactex_add_test(name SOURCES ... LIBS ... [TIMEOUT s] [LABELS ...]): one gtest binary registered with ctest
function(tactex_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main Threads::Threads)
  target_compile_definitions(${name} PRIVATE
    TACTEX_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TACTEX_PLUGIN_BUILD_DIR="${TACTEX_PLUGIN_BUILD_DIR}"
    TACTEX_BINARY_DIR="${CMAKE_BINARY_DIR}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  # DDS traffic of every test stays on this host (UDP on 127.0.0.1, shared memory)
  if(T_LABELS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}"
                         ENVIRONMENT TACTEX_DDS_LOCALHOST=1)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT}
                         ENVIRONMENT TACTEX_DDS_LOCALHOST=1)
  endif()
endfunction()

add_subdirectory(hal)
foreach(sub sim_backend exploration dds apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
# a second DDS vendor (Cyclone DDS) against the service
if(TARGET tactex-server)
  add_subdirectory(cyclone)
endif()

# another CMake project can find_package(tactex) and link tactex::hal
add_test(NAME cmake_find_package_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/cmake_consumer
          -DWORK=${CMAKE_BINARY_DIR}/consumer_test -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake_consumer/run_consumer.cmake)
set_tests_properties(cmake_find_package_consumer PROPERTIES TIMEOUT 300)

# an install moved to another prefix runs from there alone: `ctest -L install`
if(TARGET tactex)
  add_test(NAME install.moved_prefix_runs
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/moved_prefix_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
            ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  set_tests_properties(install.moved_prefix_runs PROPERTIES
    LABELS install TIMEOUT 120 ENVIRONMENT TACTEX_DDS_LOCALHOST=1)
endif()

# docs/PROTOCOL.md agrees with the QoS file, the IDL and the code's topics and codes
add_test(NAME docs.protocol_matches_the_code
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/protocol_doc_test.py ${CMAKE_SOURCE_DIR})
set_tests_properties(docs.protocol_matches_the_code PROPERTIES LABELS docs TIMEOUT 60)

# urdfdom's own checker accepts the shipped model
find_program(CHECK_URDF check_urdf REQUIRED)
add_test(NAME check_urdf_shipped_model COMMAND ${CHECK_URDF} ${CMAKE_SOURCE_DIR}/models/tactex_hand.urdf)
set_tests_properties(check_urdf_shipped_model PROPERTIES PASS_REGULAR_EXPRESSION "Successfully Parsed XML")

# a service pool across hosts: network namespaces joined by veths as the hosts
# (needs root; skipped otherwise): `ctest -L hosts`
foreach(case multicast discovery_server instance_killed)
  add_test(NAME hosts.pool_${case}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hosts/pool_hosts_test.py ${case} ${CMAKE_BINARY_DIR}
            ${CMAKE_SOURCE_DIR})
  set_tests_properties(hosts.pool_${case} PROPERTIES LABELS "reliability;hosts" TIMEOUT 600 SKIP_RETURN_CODE 77)
endforeach()
