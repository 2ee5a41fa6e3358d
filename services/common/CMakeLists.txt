find_package(spdlog REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
add_library(monorail_service service.cpp)
target_link_libraries(monorail_service PUBLIC monorail_dds monorail_adapters spdlog::spdlog
                                              tomlplusplus::tomlplusplus)
