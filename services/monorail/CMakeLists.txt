# The offline tool. CLI11 is confined to main.cpp: it is a heavy header. Its commands are of two
# kinds, in two folders: operate/ works on a crane's own files and captures, research/ on the
# simulator and the experiments.
add_executable(monorail
  main.cpp
  operate/compare_command.cpp
  operate/fuse_command.cpp
  operate/report_command.cpp
  operate/reprocess_command.cpp
  operate/sins_command.cpp
  research/paper_command.cpp
  research/simulate_command.cpp
  research/stop_trial_command.cpp
  research/synth_command.cpp
)
target_include_directories(monorail PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# reprocess runs the services' nodes (monorail_service: their configuration and the CDR of
# their topics); neither it nor report opens a DDS participant.
target_link_libraries(monorail PRIVATE monorail_adapters monorail_service monorail_capture_dds
                                       monorail_simulation_files monorail_experiments CLI11::CLI11)
