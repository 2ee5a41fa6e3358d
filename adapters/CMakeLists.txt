# The edges: files today; DDS, capture files and device protocols as they come.
find_package(tomlplusplus 3 REQUIRED)

add_library(monorail_adapters
  src/csv.cpp
  src/imu_csv.cpp
  src/line_reader.cpp
  src/nav_csv.cpp
  src/rfid_csv.cpp
  src/scenario_file.cpp
  src/simulation_csv.cpp
  src/track_files.cpp
)
target_include_directories(monorail_adapters PUBLIC include)
target_link_libraries(monorail_adapters PUBLIC monorail_core PRIVATE tomlplusplus::tomlplusplus)

# The DDS edge: the topic types generated from idl/, thin RAII over the C API, QoS and
# conversions. A library of its own, so only the services and their tests pay for Cyclone.
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET monorail_idl FILES "${PROJECT_SOURCE_DIR}/idl/monorail.idl"
              WARNINGS no-implicit-extensibility)
add_library(monorail_dds
  src/dds/convert.cpp
  src/dds/endpoints.cpp
  src/dds/entity.cpp
  src/dds/qos.cpp
  src/dds/waitset.cpp
)
target_include_directories(monorail_dds PUBLIC include)
target_link_libraries(monorail_dds PUBLIC monorail_core monorail_idl CycloneDDS::ddsc)
