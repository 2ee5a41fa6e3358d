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
