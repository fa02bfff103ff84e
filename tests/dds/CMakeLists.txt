# DDS integration tests over real Fast DDS (own domain per process).
if(TARGET tactex_dds AND TARGET tactex::scenes)
  tactex_add_test(tactex_dds_protocol_test
    SOURCES protocol_test.cpp
    LIBS tactex::dds tactex::scenes TIMEOUT 600)
  tactex_add_test(tactex_dds_robustness_test
    SOURCES robustness_test.cpp
    LIBS tactex::dds tactex::scenes tactex::idl TIMEOUT 600)
  target_include_directories(tactex_dds_robustness_test PRIVATE ${CMAKE_SOURCE_DIR}/services/dds/src)
  # what a peer writing XCDR2 gets (docs/PROTOCOL.md, data representation)
  tactex_add_test(tactex_dds_representation_test
    SOURCES representation_test.cpp
    LIBS tactex::dds tactex::scenes tactex::idl TIMEOUT 300)
  target_include_directories(tactex_dds_representation_test PRIVATE ${CMAKE_SOURCE_DIR}/services/dds/src)
  # the ROS 2 face as an rmw_fastrtps node sees it (docs/PROTOCOL.md)
  tactex_add_test(tactex_dds_ros2_face_test
    SOURCES ros2_face_test.cpp
    LIBS tactex::dds tactex::scenes tactex::idl tactex::ros2_idl TIMEOUT 300)
  target_include_directories(tactex_dds_ros2_face_test PRIVATE ${CMAKE_SOURCE_DIR}/services/dds/src)
  tactex_add_test(tactex_dds_unit_test
    SOURCES conversion_test.cpp dispatcher_test.cpp
    LIBS tactex::dds tactex::idl)
  target_include_directories(tactex_dds_unit_test PRIVATE ${CMAKE_SOURCE_DIR}/services/dds/src)
  # concurrency, crash containment, watchdog, soak: `ctest -L reliability`
  tactex_add_test(tactex_dds_reliability_test
    SOURCES reliability_test.cpp
    LIBS tactex::dds tactex::scenes tactex::exploration TIMEOUT 900 LABELS reliability)
  tactex_add_test(tactex_dds_shipped_binaries_test
    SOURCES shipped_binaries_test.cpp
    LIBS tactex::dds tactex::scenes TIMEOUT 900 LABELS reliability)
  # the protocol's promises: a pool, load, privacy, partial clouds, --local
  tactex_add_test(tactex_dds_pool_test
    SOURCES pool_test.cpp
    LIBS tactex::dds tactex::scenes TIMEOUT 900 LABELS reliability)
  # who may do what: ownership, quotas, DDS Security: `ctest -L security`
  tactex_add_test(tactex_dds_security_test
    SOURCES security_test.cpp
    LIBS tactex::dds tactex::scenes tactex::idl TIMEOUT 600 LABELS security)
  target_include_directories(tactex_dds_security_test PRIVATE ${CMAKE_SOURCE_DIR}/services/dds/src)
  tactex_add_test(tactex_dds_soak_test
    SOURCES soak_test.cpp
    LIBS tactex::dds tactex::scenes TIMEOUT 1200 LABELS reliability-soak)
  foreach(t tactex_dds_reliability_test tactex_dds_shipped_binaries_test tactex_dds_pool_test tactex_dds_soak_test
            tactex_dds_security_test)
    add_dependencies(${t} tactex-server tactex)
  endforeach()
  foreach(t tactex_dds_protocol_test tactex_dds_robustness_test tactex_dds_representation_test tactex_dds_ros2_face_test
            tactex_dds_reliability_test tactex_dds_shipped_binaries_test tactex_dds_pool_test tactex_dds_soak_test
            tactex_dds_security_test)
    foreach(p tactex_backend_stub tactex_backend_sim tactex-goal-worker)
      if(TARGET ${p})
        add_dependencies(${t} ${p})
      endif()
    endforeach()
  endforeach()
endif()
