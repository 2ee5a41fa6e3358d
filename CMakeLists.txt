cmake_minimum_required(VERSION 3.25)
project(monorail_nav VERSION 0.1.0 LANGUAGES C CXX)

# Why: the 2-core machines rebuild often; ccache makes a clean checkout's second build cheap.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

option(MONORAIL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MONORAIL_TSAN "Build with ThreadSanitizer" OFF)
option(MONORAIL_BUILD_TESTS "Build the tests" ON)
option(MONORAIL_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(MONORAIL_FUZZ "Build the fuzz targets for libFuzzer (clang), with ASan and UBSan" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(MONORAIL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MONORAIL_TSAN)
  if(MONORAIL_SANITIZE)
    message(FATAL_ERROR "MONORAIL_TSAN and MONORAIL_SANITIZE exclude each other: build them apart")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
# An instrumented build runs the code several times slower: the tests paced against the wall
# clock are left to the plain one.
if(MONORAIL_SANITIZE OR MONORAIL_TSAN)
  set(MONORAIL_INSTRUMENTED ON)
endif()
if(MONORAIL_FUZZ)
  # Coverage for libFuzzer in every library; the fuzzer's own main only in the targets.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(cmake/LayoutRule.cmake)

# Product: what the services run. Laboratory: the simulated crane and the experiments on it.
add_subdirectory(navigation)
add_subdirectory(simulation)
add_subdirectory(experiments)
add_subdirectory(adapters)
add_subdirectory(services)
monorail_keep_out_of_the_laboratory(
  "${PROJECT_SOURCE_DIR}/adapters"
  "${PROJECT_SOURCE_DIR}/services/common"
  "${PROJECT_SOURCE_DIR}/services/nodes"
  "${PROJECT_SOURCE_DIR}/services/imu"
  "${PROJECT_SOURCE_DIR}/services/sins"
  "${PROJECT_SOURCE_DIR}/services/rfid-fusion"
  "${PROJECT_SOURCE_DIR}/services/stop-advisor"
  "${PROJECT_SOURCE_DIR}/services/dispatch"
  "${PROJECT_SOURCE_DIR}/services/record"
  "${PROJECT_SOURCE_DIR}/services/replay"
  "${PROJECT_SOURCE_DIR}/services/monorail/operate"
  "${PROJECT_SOURCE_DIR}/services/monorail/commands.hpp")
monorail_link_out_of_the_laboratory(
  monorail_navigation monorail_adapters monorail_dds monorail_mcap monorail_capture_dds
  monorail_nodes monorail_service monorail-imu monorail-sins monorail-rfid-fusion
  monorail-stop-advisor monorail-dispatch monorail-record monorail-replay)
# What an integrator starts from: plain C on Cyclone DDS and idl/monorail.idl alone.
add_subdirectory(deploy/examples/dispatch-client)

if(MONORAIL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
