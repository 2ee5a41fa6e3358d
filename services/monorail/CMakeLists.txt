

# The offline tool. CLI11 is confined to main.cpp: it is a heavy header.
add_executable(monorail
  main.cpp
  paper_command.cpp
  compare_command.cpp
  fuse_command.cpp
  simulate_command.cpp
  stop_trial_command.cpp
  sins_command.cpp
  synth_command.cpp
  reprocess_command.cpp
  report_command.cpp
)
# reprocess runs the services' nodes (monorail_service: their configuration and the CDR of
# their topics); neither it nor report opens a DDS participant.
target_link_libraries(monorail PRIVATE monorail_adapters monorail_service monorail_capture_dds CLI11::CLI11)
