# The laboratory's crane: its dynamics on a surveyed, irregular rail, the cab's motion, the IMU
# and RFID reader it carries, and the drive as crane control steers it. Built on navigation's
# types and never the reverse; Eigen and the standard library otherwise.
add_library(monorail_simulation
  src/cab_trajectory.cpp
  src/classical_motion.cpp
  src/crane_dynamics.cpp
  src/drive_unit.cpp
  src/imu_error_model.cpp
  src/rfid_model.cpp
  src/simulated_crane.cpp
  src/simulation.cpp
  src/speed_profile.cpp
  src/track_geometry.cpp
  src/track_irregularity.cpp
)
target_include_directories(monorail_simulation PUBLIC include)
target_link_libraries(monorail_simulation PUBLIC monorail_navigation)
monorail_enforce_includes("${CMAKE_CURRENT_SOURCE_DIR}" navigation simulation)
