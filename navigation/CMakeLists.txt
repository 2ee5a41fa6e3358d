# What the services run: the strapdown navigation, the fusion along the rail and the stop
# advisor. Eigen and the C++ standard library only: no DDS, files or logging.
add_library(monorail_navigation
  src/alignment.cpp
  src/driver_model.cpp
  src/earth.cpp
  src/error_model.cpp
  src/imu_calibration.cpp
  src/imu_specification.cpp
  src/imu_sample_checker.cpp
  src/inertial_navigator.cpp
  src/integrity.cpp
  src/interpolated_compensation.cpp
  src/odometer.cpp
  src/rfid_pass.cpp
  src/rotation.cpp
  src/stop_advisor.cpp
  src/strapdown.cpp
  src/track_filter.cpp
  src/track_fusion.cpp
  src/track_map.cpp
  src/track_navigator.cpp
  src/track_navigator_config.cpp
)
target_include_directories(monorail_navigation PUBLIC include)
target_link_libraries(monorail_navigation PUBLIC Eigen3::Eigen)
monorail_enforce_includes("${CMAKE_CURRENT_SOURCE_DIR}" navigation)
