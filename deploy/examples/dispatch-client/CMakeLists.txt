# The dispatch client example: plain C on Cyclone DDS's C API and idl/monorail.idl, nothing
# else of monorail-nav. Built on its own against an installed Cyclone DDS:
#   cmake -S deploy/examples/dispatch-client -B build-dispatch && cmake --build build-dispatch
# (-DMONORAIL_IDL=PATH where the IDL is kept elsewhere). The project's build adds it too (the
# top-level CMakeLists.txt), and tests/dds/dispatch-example-test runs it against the services.
cmake_minimum_required(VERSION 3.16)
project(monorail_dispatch_client LANGUAGES C)

find_package(CycloneDDS REQUIRED)
set(MONORAIL_IDL "${CMAKE_CURRENT_SOURCE_DIR}/../../../idl/monorail.idl"
    CACHE FILEPATH "monorail-nav's idl/monorail.idl")
# The IDL's types are @final throughout; idlc need not warn that it assumes so elsewhere.
idlc_generate(TARGET dispatch_client_types FILES "${MONORAIL_IDL}"
              WARNINGS no-implicit-extensibility)

add_executable(dispatch-client dispatch_client.c)
set_target_properties(dispatch-client PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
                                                 C_EXTENSIONS OFF)
target_link_libraries(dispatch-client PRIVATE dispatch_client_types CycloneDDS::ddsc m)
