# Wire types: fastddsgen generates C++ into the build tree at build time.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(TACTEX_IDL_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated)

# tactex_idl_library(TARGET IDL_FILE): a static library of fastddsgen's C++
# for one IDL file, private to services/dds, apps and tests (the algorithm
# never sees wire types)
function(tactex_idl_library target idl)
  get_filename_component(stem ${idl} NAME_WE)
  set(sources ${TACTEX_IDL_OUT}/${stem}.cxx ${TACTEX_IDL_OUT}/${stem}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${sources} ${TACTEX_IDL_OUT}/${stem}.h ${TACTEX_IDL_OUT}/${stem}PubSubTypes.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${TACTEX_IDL_OUT}
    COMMAND ${FASTDDSGEN} -replace -d ${TACTEX_IDL_OUT} ${idl}
    DEPENDS ${idl}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    COMMENT "fastddsgen ${stem}.idl"
    VERBATIM)
  add_library(${target} STATIC ${sources})
  target_include_directories(${target} SYSTEM PUBLIC $<BUILD_INTERFACE:${TACTEX_IDL_OUT}>)
  target_compile_options(${target} PRIVATE -w)
  target_link_libraries(${target} PUBLIC fastrtps fastcdr)
endfunction()

# the native protocol
set(TACTEX_IDL ${CMAKE_CURRENT_SOURCE_DIR}/tactex_msgs.idl)
tactex_idl_library(tactex_idl ${TACTEX_IDL})
add_library(tactex::idl ALIAS tactex_idl)

# The ROS 2 face's types (docs/PROTOCOL.md, "ROS 2 face"), generated from the
# interface definitions in idl/ros2 (the official ROS 2 ones and tactex_msgs):
# scripts/ros2_idl.py writes them as ROS 2 IDL (rosidl_adapter) and as the
# rmw_fastrtps wire types (pkg::msg::dds_::Name_), which fastddsgen compiles.
find_program(TACTEX_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
file(GLOB_RECURSE TACTEX_ROS2_INTERFACES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/ros2/*.msg ${CMAKE_CURRENT_SOURCE_DIR}/ros2/*.srv ${CMAKE_CURRENT_SOURCE_DIR}/ros2/*.action)
set(TACTEX_ROS2_OUT ${CMAKE_CURRENT_BINARY_DIR}/ros2_idl)
set(TACTEX_ROS2_IDL ${TACTEX_ROS2_OUT}/tactex_ros2_dds.idl)
add_custom_command(
  OUTPUT ${TACTEX_ROS2_IDL}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${TACTEX_ROS2_OUT}
  COMMAND ${TACTEX_SYSTEM_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/ros2_idl.py ${CMAKE_CURRENT_SOURCE_DIR}/ros2 ${TACTEX_ROS2_OUT} > ${CMAKE_CURRENT_BINARY_DIR}/ros2_idl.log
  DEPENDS ${TACTEX_ROS2_INTERFACES} ${CMAKE_SOURCE_DIR}/scripts/ros2_idl.py
  COMMENT "ros2_idl.py idl/ros2"
  VERBATIM)
tactex_idl_library(tactex_ros2_idl ${TACTEX_ROS2_IDL})
add_library(tactex::ros2_idl ALIAS tactex_ros2_idl)
set(TACTEX_NATIVE_IDL ${TACTEX_IDL} PARENT_SCOPE)
set(TACTEX_ROS2_IDL ${TACTEX_ROS2_IDL} PARENT_SCOPE)

# the wire IDL for clients of other programs and vendors, the ROS 2 IDL, and
# tactex_msgs as a ROS 2 package a ROS user builds in their workspace
install(FILES ${TACTEX_IDL} ${TACTEX_ROS2_IDL} DESTINATION ${CMAKE_INSTALL_DATADIR}/tactex/idl)
install(DIRECTORY ${TACTEX_ROS2_OUT}/ros2/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tactex/idl/ros2)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ros2/tactex_msgs DESTINATION ${CMAKE_INSTALL_DATADIR}/tactex/ros2)
