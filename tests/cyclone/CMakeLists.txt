# A second DDS vendor against tactex-server: a Cyclone DDS 0.10 client
# (tactex_cyclone_client, Debian cyclonedds-dev) built from the installed kind
# of IDL (idl/tactex_msgs.idl and the generated tactex_ros2_dds.idl) with
# Cyclone's idlc, and its tests (labels dds;vendor; `ctest -L vendor`):
#   tactex_cyclone_native  a goal over the native protocol, the ServiceInfo disposal
#   tactex_cyclone_xcdr2   a writer offering XCDR2 only: refused, and why
#   tactex_cyclone_ros2    the ROS 2 face as an rmw_fastrtps node uses it
# Nothing here links Fast DDS or tactex's libraries.
find_package(CycloneDDS 0.10 REQUIRED)
find_package(OpenSSL REQUIRED)
include("${CycloneDDS_DIR}/idlc/Generate.cmake")

# the ROS 2 IDL is generated in idl/ (CMP0118: visible here as generated)
set_source_files_properties(${TACTEX_ROS2_IDL} PROPERTIES GENERATED TRUE)
idlc_generate(TARGET tactex_cyclone_types FILES ${TACTEX_NATIVE_IDL} ${TACTEX_ROS2_IDL} DEFAULT_EXTENSIBILITY final)
add_dependencies(tactex_cyclone_types tactex_ros2_idl)

add_executable(tactex_cyclone_client tactex_cyclone_client.cpp cyclone_ros2.cpp)
target_link_libraries(tactex_cyclone_client PRIVATE tactex_cyclone_types CycloneDDS::ddsc OpenSSL::Crypto)
target_compile_definitions(tactex_cyclone_client PRIVATE TACTEX_CYCLONE_WITH_ROS2)
target_compile_options(tactex_cyclone_client PRIVATE -Wno-missing-field-initializers)

set(_driver ${CMAKE_CURRENT_SOURCE_DIR}/run_vendor_test.py)
set(_workdir ${CMAKE_CURRENT_BINARY_DIR}/vendor_runs)
# ros2: a longer goal, so the cloud compared point for point is not a handful
set(_steps_native 300)
set(_steps_xcdr2 300)
set(_steps_ros2 2500)
foreach(mode native xcdr2 ros2)
  add_test(NAME vendor.cyclone_${mode}
           COMMAND ${TACTEX_SYSTEM_PYTHON} ${_driver} --mode ${mode} --steps ${_steps_${mode}}
                   --client $<TARGET_FILE:tactex_cyclone_client>
                   --server $<TARGET_FILE:tactex-server> --cli $<TARGET_FILE:tactex> --workdir ${_workdir})
  set_tests_properties(vendor.cyclone_${mode} PROPERTIES LABELS "dds;vendor" TIMEOUT 120)
endforeach()
