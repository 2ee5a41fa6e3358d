// monorail-imu: IMU acquisition. Reads a source of IMU samples and publishes them as ImuBatch,
// numbered, paced at the sensor's own time (or --rate times faster). Sources: `csv`, the IMU
// file format of the tools (t,dtheta_x,...,dv_z); device sources come later. A bad record is
// counted, reported with its file and line, and skipped.
#include <chrono>
#include <thread>

#include "../common/startup.hpp"
#include "monorail/adapters/dds/convert.hpp"
#include "monorail/adapters/imu_csv.hpp"

namespace monorail {
namespace {

struct ImuOptions {
  std::string source = "csv";
  std::string file;
  double rate = 1.0;
  int batch = 1;
};

class Acquisition {
 public:
  Acquisition(const std::string& crane_id, const ImuOptions& options, adapters::ImuCsvReader reader,
              dds::Participant& participant)
      : crane_id_(crane_id),
        options_(options),
        reader_(std::move(reader)),
        writer_(participant, crane_id_),
        status_(participant, "monorail-imu", crane_id) {}

  /// Publishes the whole source, or until `stopping` says so.
  void run(const dds::WaitSet& stopping) {
    status_.setState(monorail_SERVICE_RUNNING);
    waitForReaders(stopping);
    const auto start = std::chrono::steady_clock::now();
    std::optional<std::int64_t> first_ns;
    int bad_in_a_row = 0;
    while (!stopping.stopping()) {
      auto sample = reader_.next();
      if (!sample) {
        status_.rejected(sample.error().message);
        // A file that is all bad (or a device gone mad) is not read on for ever.
        if (++bad_in_a_row >= kMaxBadInARow) {
          status_.error(reader_.where() + ": " + std::to_string(kMaxBadInARow) +
                        " bad records in a row: stopping");
          break;
        }
        continue;
      }
      bad_in_a_row = 0;
      if (!sample.value()) break;  // the end of the file
      ++status_.samples_in;
      const navigation::ImuSample& s = *sample.value();
      if (!first_ns) first_ns = s.t_ns;
      batch_.push_back(s);
      if (static_cast<int>(batch_.size()) < options_.batch) continue;
      const double due_s = navigation::secondsFromNanoseconds(s.t_ns - *first_ns) / options_.rate;
      std::this_thread::sleep_until(start + std::chrono::duration<double>(due_s));
      publish();
      status_.beat();
    }
    if (!batch_.empty()) publish();
    // Let the last samples reach the readers before the writer goes.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    status_.setState(monorail_SERVICE_STOPPING);
    spdlog::info("{} samples published in {} batches, {} bad records skipped", status_.samples_out,
                 sequence_, status_.samples_rejected);
  }

 private:
  /// A few seconds for the SINS to be matched: samples written before are lost to it.
  void waitForReaders(const dds::WaitSet& stopping) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (writer_.matchedReaders() == 0 && !stopping.stopping() &&
           std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  void publish() {
    monorail_ImuBatch sample;
    dds::toDds(crane_id_, ++sequence_, batch_, monorail_IMU_STATUS_OK, storage_, sample);
    if (const std::string failed = writer_.write(sample); !failed.empty()) {
      status_.error(failed);
    } else {
      status_.samples_out += batch_.size();
    }
    batch_.clear();
  }

  static constexpr int kMaxBadInARow = 1000;

  std::string crane_id_;
  ImuOptions options_;
  adapters::ImuCsvReader reader_;
  dds::Writer<monorail_ImuBatch> writer_;
  service::Status status_;
  std::vector<navigation::ImuSample> batch_;
  std::vector<monorail_ImuIncrement> storage_;
  std::uint64_t sequence_ = 0;
};

}  // namespace
}  // namespace monorail

int main(int argc, char** argv) {
  using namespace monorail;
  service::Startup startup("monorail-imu", "IMU acquisition of one crane");
  ImuOptions options;
  CLI::App& app = startup.app();
  app.add_option("--source", options.source, "where the samples come from")
      ->check(CLI::IsMember({"csv"}));
  app.add_option("--file", options.file, "with csv: the IMU file")->required();
  app.add_option("--rate", options.rate, "sensor seconds per second")
      ->check(CLI::Range(0.01, 1000.0));
  app.add_option("--batch", options.batch, "samples per ImuBatch")->check(CLI::Range(1, 64));
  if (!startup.start(argc, argv)) return startup.exitCode();
  auto reader = adapters::ImuCsvReader::open(options.file);
  if (!reader) return startup.fail(reader.error().message);
  startup.announce();
  return startup.run([&](dds::Participant& participant) {
    dds::WaitSet waitset(participant);
    startup.signals().notify(waitset);
    Acquisition acquisition(startup.settings().crane_id, options, std::move(reader).value(),
                            participant);
    acquisition.run(waitset);
  });
}
