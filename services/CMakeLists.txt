add_subdirectory(monorail)
