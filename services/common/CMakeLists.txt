# What the services share: configuration, start-up, logging and the status heartbeat.
find_package(spdlog REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2.1 CONFIG REQUIRED)
# The services' logic without DDS (sins, fusion, advisor): the services host them, and
# `monorail reprocess` runs them on a capture.
add_library(monorail_nodes ../nodes/report.cpp ../nodes/sins_node.cpp ../nodes/fusion_node.cpp
                           ../nodes/advisor_node.cpp ../nodes/checkpoint.cpp)
find_package(ZLIB REQUIRED)
target_link_libraries(monorail_nodes PUBLIC monorail_dds monorail_adapters spdlog::spdlog PRIVATE ZLIB::ZLIB)
add_library(monorail_service service.cpp startup.cpp node_settings.cpp checkpoint_file.cpp checkpoints.cpp)
target_link_libraries(monorail_service PUBLIC monorail_nodes monorail_dds monorail_adapters spdlog::spdlog
                                              CLI11::CLI11
                                       PRIVATE tomlplusplus::tomlplusplus)
