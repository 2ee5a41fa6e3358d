# The experiments run on the simulator: the reference paper's case, reproduced, and the
# closed-loop stop trial.
add_library(monorail_experiments src/paper_case.cpp src/stop_trial.cpp)
target_include_directories(monorail_experiments PUBLIC include)
find_package(Threads REQUIRED)  # the stop trial runs its stops in parallel
target_link_libraries(monorail_experiments PUBLIC monorail_simulation PRIVATE Threads::Threads)
monorail_enforce_includes("${CMAKE_CURRENT_SOURCE_DIR}" navigation simulation experiments)
