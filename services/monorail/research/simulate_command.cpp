// `monorail simulate`: a scenario file and a seed to imu.csv, rfid.csv, truth.csv, track.csv,
// tags.csv and (with a drive) drive.csv; the same scenario and seed give the same files, byte for
// byte.
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "commands.hpp"
#include "monorail/adapters/simulation/scenario_file.hpp"
#include "monorail/adapters/simulation/simulation_csv.hpp"

namespace monorail::tool {

namespace {

navigation::Result<navigation::Success> run(const SimulateOptions& options) {
  auto scenario = adapters::loadScenario(options.scenario_path);
  if (!scenario) return scenario.error();
  std::error_code error;
  std::filesystem::create_directories(options.out_dir, error);
  if (error) {
    return navigation::Error{options.out_dir + ": cannot create the folder: " + error.message()};
  }
  auto sink = adapters::SimulationCsvSink::create(options.out_dir, scenario.value().drive.enabled);
  if (!sink) return sink.error();
  simulation::simulate(scenario.value(), options.seed, *sink.value());
  return sink.value()->close();
}

}  // namespace

int runSimulate(const SimulateOptions& options) {
  if (const auto done = run(options); !done) {
    std::fprintf(stderr, "monorail simulate: %s\n", done.error().message.c_str());
    return kExitBadInput;
  }
  std::printf("monorail simulate: %s with seed %llu written to %s\n", options.scenario_path.c_str(),
              static_cast<unsigned long long>(options.seed), options.out_dir.c_str());
  return kExitOk;
}

}  // namespace monorail::tool
