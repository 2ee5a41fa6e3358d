find_package(CLI11 2.1 CONFIG REQUIRED)
add_subdirectory(monorail)
add_subdirectory(common)

# The DDS services, each its own executable (issue 5). CLI11 only in their main.cpp.
foreach(service imu rfid sins rfid-fusion stop-advisor sim dispatch)
  add_executable(monorail-${service} ${service}/main.cpp)
  target_link_libraries(monorail-${service} PRIVATE monorail_service)
endforeach()
target_link_libraries(monorail-imu PRIVATE monorail_devices)
target_link_libraries(monorail-rfid PRIVATE monorail_devices)
# The simulated crane is laboratory: the scenario files and the stop trial's judgement.
target_link_libraries(monorail-sim PRIVATE monorail_simulation_files monorail_experiments)

# Capture and replay of the topics (issue 6).
foreach(tool record replay)
  add_executable(monorail-${tool} ${tool}/main.cpp)
  target_link_libraries(monorail-${tool} PRIVATE monorail_service monorail_mcap)
endforeach()
target_sources(monorail-replay PRIVATE replay/targets_in_step.cpp)
target_link_libraries(monorail-replay PRIVATE monorail_capture_dds)
