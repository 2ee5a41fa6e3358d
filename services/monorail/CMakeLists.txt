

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
)
target_link_libraries(monorail PRIVATE monorail_adapters CLI11::CLI11)
