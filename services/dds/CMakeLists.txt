# DDS edge of tactex: IDL <-> core conversion, goal server, client, QoS.
# Fast DDS headers stay in the src/*.cpp files; the public headers are pure C++.
# SQLite keeps the service's goal state (src/goal_store.cpp).
# OpenSSL's libcrypto hashes the goals' cancel tokens (src/ownership.cpp).
# The ROS 2 face (src/ros2_face.cpp) resolves scene names with tactex::scenes.
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)
add_library(tactex_dds SHARED
  src/protocol.cpp
  src/service_config.cpp
  src/transport.cpp
  src/dds_participant.cpp
  src/idl_conversion.cpp
  src/goal_validation.cpp
  src/goal_worker.cpp
  src/goal_process.cpp
  src/worker_pipe.cpp
  src/goal_store.cpp
  src/goal_dispatcher.cpp
  src/goal_publisher.cpp
  src/service_endpoints.cpp
  src/ownership.cpp
  src/exploration_service.cpp
  src/exploration_service_publish.cpp
  src/exploration_service_commands.cpp
  src/ros2_face.cpp
  src/ros2_face_topics.cpp
  src/exploration_client.cpp
  src/warm_heap_reserve.cpp
)
tactex_layer_library(tactex_dds dds)
target_link_libraries(tactex_dds
  PUBLIC tactex::exploration tactex::hal
  PRIVATE tactex::idl tactex::ros2_idl tactex::scenes yaml-cpp SQLite::SQLite3 OpenSSL::Crypto Threads::Threads)

# One running goal's backend in its own process (ServiceConfig::goal_isolation):
# started by the service, spoken to over two pipes (src/worker_pipe.hpp).
add_executable(tactex-goal-worker src/worker_main.cpp)
target_link_libraries(tactex-goal-worker PRIVATE tactex_dds tactex::idl tactex_version yaml-cpp Threads::Threads)
install(TARGETS tactex-goal-worker DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/tactex)
tactex_install_rpath(tactex-goal-worker ${CMAKE_INSTALL_LIBEXECDIR}/tactex)
install(FILES ${CMAKE_SOURCE_DIR}/config/tactex_qos.xml ${CMAKE_SOURCE_DIR}/config/tactex_service.yaml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/tactex/config)
