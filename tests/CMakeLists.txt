find_package(GTest REQUIRED)
include(GoogleTest)

# What the services run, driven where a test needs a moving crane by the simulation (as PX4's
# EKF tests drive it through a sensor simulator).
add_executable(navigation_tests
  navigation/alignment_test.cpp
  navigation/coning_sculling_test.cpp
  navigation/driver_model_test.cpp
  navigation/earth_test.cpp
  navigation/error_model_test.cpp
  navigation/imu_sample_checker_test.cpp
  navigation/imu_specification_test.cpp
  navigation/inertial_navigator_test.cpp
  navigation/integrity_test.cpp
  navigation/odometer_test.cpp
  navigation/interpolated_compensation_test.cpp
  navigation/rfid_pass_test.cpp
  navigation/rotation_test.cpp
  navigation/stop_advisor_test.cpp
  navigation/strapdown_test.cpp
  navigation/track_filter_test.cpp
  navigation/track_fusion_test.cpp
  navigation/track_map_test.cpp
  navigation/track_navigator_test.cpp
)
# libquadmath: the coning and sculling residuals are evaluated in quadruple precision.
target_link_libraries(navigation_tests PRIVATE monorail_navigation monorail_simulation
                                               GTest::gtest_main quadmath)
target_compile_options(navigation_tests PRIVATE -Wno-pedantic)  # __float128 is a GNU extension
gtest_discover_tests(navigation_tests DISCOVERY_MODE PRE_TEST)

# The simulated crane itself: its dynamics, rail, cab and reader against closed forms.
add_executable(simulation_tests
  simulation/cab_trajectory_test.cpp
  simulation/crane_dynamics_test.cpp
  simulation/drive_unit_test.cpp
  simulation/rfid_model_test.cpp
  simulation/track_irregularity_test.cpp
)
target_link_libraries(simulation_tests PRIVATE monorail_simulation GTest::gtest_main)
gtest_discover_tests(simulation_tests DISCOVERY_MODE PRE_TEST)

add_executable(adapter_tests
  adapters/csv_test.cpp
  adapters/drive_csv_test.cpp
  adapters/imu_csv_test.cpp
  adapters/nav_csv_test.cpp
  adapters/rfid_csv_test.cpp
  adapters/track_files_test.cpp
  adapters/mcap_test.cpp
)
target_link_libraries(adapter_tests PRIVATE monorail_adapters monorail_mcap GTest::gtest_main)
gtest_discover_tests(adapter_tests DISCOVERY_MODE PRE_TEST)

# Devices on serial lines: protocols, the device clock, the raw line on a pseudo-terminal.
add_executable(device_tests adapters/devices_test.cpp adapters/llrp_test.cpp)
target_link_libraries(device_tests PRIVATE monorail_devices GTest::gtest_main util)
gtest_discover_tests(device_tests DISCOVERY_MODE PRE_TEST)
find_package(CLI11 2.1 CONFIG REQUIRED)
add_executable(monorail-kvh-emulator devices/kvh_emulator.cpp)
target_link_libraries(monorail-kvh-emulator PRIVATE monorail_devices monorail_adapters CLI11::CLI11
                                                    util)

# The DDS edge's codecs for captures (CDR, recorded QoS, replay keys, the order of stop
# targets): no participant needed.
add_executable(capture_codec_tests adapters/capture_codec_test.cpp adapters/capture_targets_test.cpp)
target_link_libraries(capture_codec_tests PRIVATE monorail_capture_dds GTest::gtest_main)
gtest_discover_tests(capture_codec_tests DISCOVERY_MODE PRE_TEST)

# The DDS wrappers in one process, with a participant on loopback: a domain for each build,
# since the plain and the sanitized suites may run at once.
add_executable(dds_adapter_tests adapters/dds_listener_test.cpp adapters/dds_security_test.cpp)
target_link_libraries(dds_adapter_tests PRIVATE monorail_dds GTest::gtest_main)
# Its participant names the loopback configuration itself: run by hand, it still stays on lo.
# The credentials' test makes its PKI with deploy/security/make-pki.
target_compile_definitions(dds_adapter_tests PRIVATE
  MONORAIL_LOOPBACK_CONFIG="file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml"
  MONORAIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(MONORAIL_INSTRUMENTED)
  target_compile_definitions(dds_adapter_tests PRIVATE MONORAIL_TEST_DOMAIN=25)
else()
  target_compile_definitions(dds_adapter_tests PRIVATE MONORAIL_TEST_DOMAIN=24)
endif()
gtest_discover_tests(dds_adapter_tests DISCOVERY_MODE PRE_TEST PROPERTIES
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")

# The services' nodes (SINS, fusion, advisor) in one process, without DDS, and the services'
# checkpoint files.
add_executable(nodes_tests nodes/nodes_test.cpp nodes/outbox_test.cpp nodes/checkpoint_test.cpp
                           nodes/checkpoint_file_test.cpp)
target_link_libraries(nodes_tests PRIVATE monorail_nodes monorail_service monorail_simulation
                                          GTest::gtest_main)
gtest_discover_tests(nodes_tests DISCOVERY_MODE PRE_TEST)

add_executable(cli_tests cli/compare_synth_cli_test.cpp cli/fuse_cli_test.cpp cli/paper_cli_test.cpp cli/report_cli_test.cpp cli/simulate_cli_test.cpp cli/sins_cli_test.cpp)
# The report's test writes its captures: the topics' CDR and MCAP.
target_link_libraries(cli_tests PRIVATE monorail_adapters monorail_capture_dds GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE MONORAIL_TOOL="$<TARGET_FILE:monorail>"
                                           MONORAIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_tests monorail)
gtest_discover_tests(cli_tests DISCOVERY_MODE PRE_TEST)

if(MONORAIL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(strapdown_bench bench/strapdown_bench.cpp)
  target_link_libraries(strapdown_bench PRIVATE monorail_simulation benchmark::benchmark)
  # The services' end-to-end latency, listening beside them (tests/bench/dds-bench).
  add_executable(monorail-latency bench/dds_latency.cpp)
  target_link_libraries(monorail-latency PRIVATE monorail_service)
endif()

# Keeps the benchmark building and running; it asserts nothing about time (see tests/bench/run).
if(MONORAIL_BUILD_BENCHMARKS)
  add_test(NAME strapdown_bench_smoke
           COMMAND strapdown_bench --benchmark_min_time=0.001 --benchmark_filter=N:4)
endif()

# The multi-process tests' probe: publishes garbage, waits for statuses and advisories.
add_executable(monorail-probe dds/probe.cpp)
target_link_libraries(monorail-probe PRIVATE monorail_service monorail_devices)

# The services as separate processes (tests/dds/*-test). Serial: they pace simulated cranes
# against the wall clock and need both cores. Not under the sanitizers, which slow the chain
# below the pace of its simulated clock.
if(NOT MONORAIL_INSTRUMENTED)
  # Each navigation service killed once at a random moment and restarted: the restart
  # campaign's short form (tests/restart-campaign runs 20 of each).
  foreach(killed sins:22 fusion:35 advisor:36)
    string(REPLACE ":" ";" killed ${killed})
    list(GET killed 0 service)
    list(GET killed 1 domain)
    add_test(NAME dds_${service}_killed_and_restarted
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dds/restart-test --kill ${service} --domain ${domain})
    set_tests_properties(dds_${service}_killed_and_restarted PROPERTIES
      RUN_SERIAL TRUE TIMEOUT 180
      ENVIRONMENT "MONORAIL_BIN=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
  endforeach()
  add_test(NAME dds_two_cranes_chain COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dds/chain-test 17)
  set_tests_properties(dds_two_cranes_chain PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 300
    ENVIRONMENT "MONORAIL_BIN=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
  # Two cranes with every process dropping 5 % of what it sends: nothing of the navigation's
  # inputs lost, no write timed out (tests/dds/lossy-test).
  add_test(NAME dds_lossy_links COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dds/lossy-test 27)
  set_tests_properties(dds_lossy_links PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 180
    ENVIRONMENT "MONORAIL_BIN=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
  # A reader that takes nothing for 18 s beside a writer far faster: the keep-all queues'
  # bounds, which side waits, which sample is dropped (tests/dds/bound-test).
  add_test(NAME dds_keep_all_queues_bounded COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dds/bound-test 38)
  set_tests_properties(dds_keep_all_queues_bounded PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 90
    ENVIRONMENT "MONORAIL_BIN=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
  # Two cranes beside a busy loop on each core: no false claim, late advice seen and stood on
  # (tests/dds/hog-test; with the run without the hog beside it, a command of its own).
  add_test(NAME dds_two_cranes_beside_a_cpu_hog COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dds/hog-test --hog-only --domain 37)
  set_tests_properties(dds_two_cranes_beside_a_cpu_hog PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 300
    ENVIRONMENT "MONORAIL_BIN=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
  # The dispatch client example (deploy/examples/dispatch-client/) against one crane's services.
  add_test(NAME dds_dispatch_client_example
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dds/dispatch-example-test 19)
  set_tests_properties(dds_dispatch_client_example PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 90
    ENVIRONMENT "MONORAIL_BIN=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
  # Two hosts in network namespaces made by the test, joined by a veth pair (needs root).
  add_test(NAME dds_two_hosts_netns COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dds/netns-test 23)
  set_tests_properties(dds_two_hosts_netns PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 120 SKIP_RETURN_CODE 77
    ENVIRONMENT "MONORAIL_BIN=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
endif()

# The serial IMU on a pseudo-terminal, at 1 kHz in real time with faults on the line and the
# cable pulled (tests/devices/serial-imu-test): paced, so not under the sanitizers.
if(NOT MONORAIL_INSTRUMENTED)
  add_test(NAME device_serial_imu COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/devices/serial-imu-test --domain 29)
  set_tests_properties(device_serial_imu PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 120
    ENVIRONMENT "MONORAIL_BIN=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
endif()

# monorail-rfid publishing a file's reads, paced 20 times its time (tests/devices/rfid-file-test):
# its times are the file's, not the wall clock's, so it runs beside the others.
add_test(NAME device_rfid_file COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/devices/rfid-file-test 33)
set_tests_properties(device_rfid_file PROPERTIES
  TIMEOUT 120
  ENVIRONMENT "MONORAIL_BIN=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")

# Both device edges at once, the reader played by llrpjs on loopback TCP, a simulated run at real
# time (tests/devices/llrp-test): paced, so not under the sanitizers. The short form, past one
# tag (about 1.5 min); the script's default drives past two (about 2.5 min).
if(NOT MONORAIL_INSTRUMENTED)
  add_test(NAME device_llrp_reader COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/devices/llrp-test --domain 31 --port 15084 --cruise 60)
  set_tests_properties(device_llrp_reader PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 300
    ENVIRONMENT "MONORAIL_BIN=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
endif()

# Capture, replay, reprocessing and reports end to end (tests/capture/capture-test), judged
# with @mcap/core: paced like the chain test, so not under the sanitizers.
if(NOT MONORAIL_INSTRUMENTED)
  add_test(NAME capture_started_midrun COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/capture/midrun-test 34)
  set_tests_properties(capture_started_midrun PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 180
    ENVIRONMENT "MONORAIL_BIN=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
  add_test(NAME capture_record_replay_reprocess COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/capture/capture-test 26)
  set_tests_properties(capture_record_replay_reprocess PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 240
    ENVIRONMENT "MONORAIL_BIN=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
endif()

# The integrity campaign's short form: one stop on every member of the crane family, tabulated
# (the campaign itself is tests/integrity-campaign). 14 simulated stops: too slow for the
# sanitizers' build.
if(NOT MONORAIL_INSTRUMENTED)
  add_test(NAME integrity_campaign_smoke
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integrity-campaign --smoke ${CMAKE_BINARY_DIR}/integrity-smoke)
  set_tests_properties(integrity_campaign_smoke PROPERTIES
    TIMEOUT 300 ENVIRONMENT "MONORAIL_BIN=${CMAKE_BINARY_DIR}/bin")
endif()

# The golden capture (tests/golden/README.md): the nodes, run offline on its inputs, give its
# outputs byte for byte. Any change of the numerics fails it until it is taken in on purpose.
add_test(NAME golden_reprocess
         COMMAND monorail reprocess ${CMAKE_CURRENT_SOURCE_DIR}/golden/demo.mcap --check)

# A multi-process test that is not paced, so it runs under the sanitizers too: each build on a
# domain of its own (the plain build's or the sanitized one's), passed as the script's argument.
function(add_unpaced_bus_test name script plain_domain sanitized_domain)
  if(MONORAIL_INSTRUMENTED)
    set(domain ${sanitized_domain})
  else()
    set(domain ${plain_domain})
  endif()
  add_test(NAME ${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dds/${script} ${domain})
  set_tests_properties(${name} PROPERTIES
    TIMEOUT 120
    ENVIRONMENT "MONORAIL_BIN=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
endfunction()
# Garbage on every input, and a late-joining advisor (tests/dds/garbage-test).
add_unpaced_bus_test(dds_garbage_and_late_joiner garbage-test 20 21)
# DDS Security (tests/dds/security-test): who may join, write and read; bad credentials refused
# at start; a secure capture replayed into the test domain, the domain after the given one.
add_unpaced_bus_test(dds_security security-test 40 42)

# Bad service configurations: exit code 2 and a message naming file and key (tests/dds/config-test).
add_test(NAME dds_services_refuse_bad_configuration COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dds/config-test)
set_tests_properties(dds_services_refuse_bad_configuration PROPERTIES
  TIMEOUT 60 ENVIRONMENT "MONORAIL_BIN=${CMAKE_BINARY_DIR}/bin")

# Fuzz targets of the decoders of outside input (tests/fuzz/): with MONORAIL_FUZZ, libFuzzer's
# binaries that tests/fuzz/run drives; in the suite, each target given its corpus once.
set(fuzz_targets csv_readers track_files crane_config scenario_files mcap_reader cdr_decoders
                 imu_device llrp_messages checkpoint_file)
set(fuzz_csv_readers_libraries monorail_adapters)
set(fuzz_track_files_libraries monorail_adapters)
set(fuzz_crane_config_libraries monorail_service)
set(fuzz_scenario_files_libraries monorail_simulation_files)
set(fuzz_mcap_reader_libraries monorail_mcap)
set(fuzz_cdr_decoders_libraries monorail_dds)
set(fuzz_imu_device_libraries monorail_devices)
set(fuzz_llrp_messages_libraries monorail_devices)
set(fuzz_checkpoint_file_libraries monorail_service)
foreach(target ${fuzz_targets})
  if(MONORAIL_FUZZ)
    add_executable(fuzz_${target} fuzz/${target}.cpp)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${target} fuzz/${target}.cpp fuzz/replay_inputs.cpp)
    add_test(NAME fuzz_corpus_${target}
             COMMAND fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${target})
  endif()
  target_link_libraries(fuzz_${target} PRIVATE ${fuzz_${target}_libraries})
endforeach()
