# The edges: files today; DDS, capture files and device protocols as they come.
find_package(tomlplusplus 3 REQUIRED)

add_library(monorail_adapters
  src/csv.cpp
  src/imu_csv.cpp
  src/line_reader.cpp
  src/nav_csv.cpp
  src/drive_csv.cpp
  src/rfid_csv.cpp
  src/track_files.cpp
)
target_include_directories(monorail_adapters PUBLIC include)
target_link_libraries(monorail_adapters PUBLIC monorail_navigation)

# Devices: their protocols (pure, fuzzed), their clocks, the serial line and the TCP link.
add_library(monorail_devices src/devices/kvh1750.cpp src/devices/device_clock.cpp
                             src/devices/imu_device.cpp src/devices/serial_port.cpp
                             src/devices/llrp.cpp src/devices/reader_clock.cpp
                             src/devices/tcp_connection.cpp src/devices/file_descriptor.cpp)
target_include_directories(monorail_devices PUBLIC include)
target_link_libraries(monorail_devices PUBLIC monorail_navigation)

# The simulator's files: scenarios (TOML) in, a simulated run's CSV files out.
add_library(monorail_simulation_files src/simulation/scenario_file.cpp
                                      src/simulation/simulation_csv.cpp)
target_link_libraries(monorail_simulation_files PUBLIC monorail_adapters monorail_simulation
                                                PRIVATE tomlplusplus::tomlplusplus)

# The DDS edge: the topic types generated from idl/, thin RAII over the C API, QoS and
# conversions. A library of its own, so only the services and their tests pay for Cyclone.
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET monorail_idl FILES "${PROJECT_SOURCE_DIR}/idl/monorail.idl"
              WARNINGS no-implicit-extensibility)
# The IDL text goes into the library: a capture's schemas are the source of the types.
file(READ "${PROJECT_SOURCE_DIR}/idl/monorail.idl" MONORAIL_IDL_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/idl/monorail.idl")
configure_file(src/dds/project_topics.cpp.in project_topics.cpp @ONLY)
add_library(monorail_dds
  ${CMAKE_CURRENT_BINARY_DIR}/project_topics.cpp
  src/dds/raw_cdr.cpp
  src/dds/capture_schemas.cpp
  src/dds/cdr.cpp
  src/dds/recorded_qos.cpp
  src/dds/convert.cpp
  src/dds/endpoints.cpp
  src/dds/listener.cpp
  src/dds/entity.cpp
  src/dds/qos.cpp
  src/dds/security.cpp
  src/dds/waitset.cpp
)
# The generated types' source goes into this library once (idlc_generate's target carries it
# as an interface source, which every consumer would compile again); their header is public.
target_include_directories(monorail_dds PUBLIC include ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(monorail_dds PUBLIC monorail_navigation CycloneDDS::ddsc PRIVATE monorail_idl)
# DDS Security: Cyclone's builtin plugins (Debian ships them beside libddsc, outside the
# loader's path, so they are named by their full path), and OpenSSL to check credentials
# before a participant joins: the same library the plugins use, so a certificate reads alike.
find_package(OpenSSL 3 REQUIRED)
find_path(MONORAIL_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
          PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}
          NO_DEFAULT_PATH REQUIRED)
target_compile_definitions(monorail_dds PRIVATE
  MONORAIL_DDS_SECURITY_PLUGIN_DIR="${MONORAIL_DDS_SECURITY_PLUGIN_DIR}")
target_link_libraries(monorail_dds PRIVATE OpenSSL::Crypto)

# Capture files (MCAP): no DDS here, so the readers of captures (reports, tests) need none.
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
add_library(monorail_mcap src/mcap/writer.cpp src/mcap/reader.cpp)
target_include_directories(monorail_mcap PUBLIC include)
target_link_libraries(monorail_mcap PUBLIC monorail_navigation PRIVATE ZLIB::ZLIB PkgConfig::ZSTD)

# What a capture says of its DDS samples' order, for the tools that feed them to the nodes
# again (reprocess, replay).
add_library(monorail_capture_dds src/dds/capture_targets.cpp)
target_link_libraries(monorail_capture_dds PUBLIC monorail_dds monorail_mcap)
