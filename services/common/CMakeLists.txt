# What the services share: configuration, start-up, logging and the status heartbeat.
find_package(spdlog REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2.1 CONFIG REQUIRED)
add_library(monorail_service service.cpp startup.cpp)
target_link_libraries(monorail_service PUBLIC monorail_dds monorail_adapters spdlog::spdlog
                                              CLI11::CLI11
                                       PRIVATE tomlplusplus::tomlplusplus)
