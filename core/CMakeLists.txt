# The numerics. Eigen and the C++ standard library only: no DDS, files or logging.
add_library(monorail_core
  src/alignment.cpp
  src/cab_trajectory.cpp
  src/classical_motion.cpp
  src/crane_dynamics.cpp
  src/driver_model.cpp
  src/earth.cpp
  src/error_model.cpp
  src/imu_calibration.cpp
  src/imu_error_model.cpp
  src/imu_sample_checker.cpp
  src/inertial_navigator.cpp
  src/interpolated_compensation.cpp
  src/paper_case.cpp
  src/rfid_model.cpp
  src/rfid_pass.cpp
  src/rotation.cpp
  src/simulated_crane.cpp
  src/simulation.cpp
  src/speed_profile.cpp
  src/stop_advisor.cpp
  src/stop_trial.cpp
  src/strapdown.cpp
  src/track_geometry.cpp
  src/track_filter.cpp
  src/track_irregularity.cpp
  src/track_map.cpp
  src/track_fusion.cpp
  src/track_navigator.cpp
  src/track_navigator_config.cpp
)
target_include_directories(monorail_core PUBLIC include)
find_package(Threads REQUIRED)  # the stop trial runs its stops in parallel
target_link_libraries(monorail_core PUBLIC Eigen3::Eigen PRIVATE Threads::Threads)

# Enforce the layout rule: any include that is neither Eigen, the standard library nor core
# itself stops the configure step, so a stray DDS or logging header never slips in.
file(GLOB_RECURSE core_sources CONFIGURE_DEPENDS include/*.hpp src/*.cpp)
foreach(source IN LISTS core_sources)
  file(STRINGS "${source}" includes REGEX "^[ \t]*#[ \t]*include")
  foreach(line IN LISTS includes)
    if(NOT line MATCHES "#[ \t]*include[ \t]*(<Eigen/[A-Za-z]+>|<[a-z_]+>|\"monorail/core/[a-z_]+\\.hpp\")")
      message(FATAL_ERROR "core/ may include only Eigen, the standard library and core: ${source}: ${line}")
    endif()
  endforeach()
endforeach()
