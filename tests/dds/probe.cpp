// monorail-probe: the multi-process tests' hand on the bus. It publishes what a broken or
// hostile producer would (NaN, time going backwards, sequence gaps, empty keys), a plain
// FusedPose, and waits for a service's status or an advisory, printing what it found as
// key=value lines for the test script to judge.
//   monorail-probe --config F garbage-imu | garbage-rfid | garbage-pose
//   monorail-probe --config F pose --chainage S
//   monorail-probe --config F status --service NAME [--min-rejected N] [--min-noticed N]
//                  [--min-in N] [--seconds S]   (noticed: deadlines missed plus liveliness
//                  lost; in: samples taken)
//   monorail-probe --config F advisory [--seconds S]
//   monorail-probe --config F imu-batches [--seconds S]   (every ImuBatch sample of the crane
//                  for S seconds, or until 3 s without one after the first: a CSV line each,
//                  sequence,flags,t_ns,dtheta_x,...,dv_z,taken_ns, taken_ns the probe's
//                  CLOCK_MONOTONIC when it took the batch)
//   monorail-probe --config F poses [--seconds S]   (every FusedPose of the crane, the same
//                  way: t_ns,chainage_m,sigma_chainage_m,speed_mps,protection_level_m)
//   monorail-probe --config F reads [--seconds S]   (every RfidRead of the crane, the same
//                  way: sequence,t_ns,epc,antenna,rssi_dbm,taken_ns)
//   monorail-probe --config F flood-imu --count N   (N batches of the crane as fast as the
//                  writer takes them: written=, lost=, not_sent= the sequence numbers whose
//                  write failed)
//   monorail-probe --config F hold-imu --seconds S   (a reader of the crane's batches that takes
//                  nothing for S seconds, then all until 3 s without one: taken=, missing= the
//                  sequence numbers skipped, held_back= the samples its full history refused)
//   monorail-probe --config F discover [--seconds S]   (the other participants' writers of the
//                  project's topics it discovers: what a participant without credentials sees)
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <thread>

#include "../../services/common/startup.hpp"
#include "monorail/adapters/dds/capture_schemas.hpp"
#include "monorail/adapters/dds/convert.hpp"
#include "monorail/adapters/devices/file_descriptor.hpp"

namespace {

using namespace monorail;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Writers need a moment to be matched by readers before they write, and a moment after.
template <typename T>
void publishAll(dds::Participant& participant, const std::string& crane,
                const std::vector<T>& samples) {
  dds::Writer<T> writer(participant, crane);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (writer.matchedReaders() == 0 && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (const T& sample : samples) {
    if (const std::string failed = writer.write(sample); !failed.empty()) {
      std::fprintf(stderr, "%s\n", failed.c_str());
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::printf("published=%zu\n", samples.size());
}

/// Six bad batches: a NaN, a time going backwards, a sequence gap, a duplicate, an empty
/// crane (dropped as another crane's), then two good ones around them.
void garbageImu(dds::Participant& participant, const std::string& crane) {
  std::vector<std::vector<monorail_ImuIncrement>> storage(8);
  std::vector<monorail_ImuBatch> batches(8);
  const auto batch = [&](std::size_t i, std::uint64_t sequence, std::int64_t t_ns, double value) {
    const navigation::ImuSample sample{t_ns, Eigen::Vector3d(value, 0, 0),
                                       Eigen::Vector3d(0, 0, 0.098)};
    dds::toDds(crane, sequence, {sample}, monorail_IMU_STATUS_OK, storage[i], batches[i]);
  };
  batch(0, 1, 10'000'000, 0.0);
  batch(1, 2, 20'000'000, kNaN);  // not finite
  batch(2, 3, 15'000'000, 0.0);   // time backwards
  batch(3, 7, 30'000'000, 0.0);   // sequence gap (4..6 lost)
  batch(4, 7, 30'000'000, 0.0);   // duplicate
  batch(5, 8, 40'000'000, 1e9);   // out of range
  batch(6, 9, 50'000'000, 0.0);
  batch(7, 10, 60'000'000, std::numeric_limits<double>::infinity());
  publishAll(participant, crane, batches);
}

void garbageRfid(dds::Participant& participant, const std::string& crane) {
  std::vector<monorail_RfidRead> reads(3);
  dds::toDds(crane, 1, navigation::RfidRead{1'000'000, 1, "E2801160", 1, kNaN}, reads[0]);
  dds::toDds(crane, 2, navigation::RfidRead{2'000'000, 1, "E2801160", 1, 500.0}, reads[1]);
  dds::toDds(crane, 3, navigation::RfidRead{3'000'000, 1, "E2801160", 1, -60.0}, reads[2]);
  reads[2].epc[0] = '\0';  // empty EPC
  publishAll(participant, crane, reads);
}

monorail_FusedPose plainPose(const std::string& crane, double chainage_m) {
  navigation::FusedState state;
  state.t_ns = 1'000'000'000;
  state.status = navigation::NavigationStatus::kNavigating;
  state.standing_still = true;
  state.chainage_m = chainage_m;
  state.sigma_chainage_m = 0.01;
  state.sigma_speed_mps = 0.001;
  state.position = {0.697, 2.03, 0.0};
  monorail_FusedPose pose;
  dds::toDds(crane, state, {1, 1, state.t_ns}, pose);
  return pose;
}

void garbagePose(dds::Participant& participant, const std::string& crane) {
  std::vector<monorail_FusedPose> poses(4, plainPose(crane, 10.0));
  poses[0].chainage_m = kNaN;
  poses[1].sigma_chainage_m = -1.0;
  poses[2].q_nb[0] = 2.0;  // not a unit quaternion
  // Numbered 1 to 3, then a sound pose numbered 7: three lost on the way.
  for (std::size_t i = 0; i < poses.size(); ++i) poses[i].sequence_number = i + 1;
  poses[3].sequence_number = 7;
  publishAll(participant, crane, poses);
}

/// Waits for a sample on topic T of this crane that `accept` takes; prints it with `print`.
template <typename T, typename Accept, typename Print>
bool waitFor(dds::Participant& participant, const std::string& partition, service::Startup& startup,
             double seconds, Accept&& accept, Print&& print) {
  dds::Reader<T> reader(participant, partition);
  dds::WaitSet waitset(participant);
  waitset.attach(reader.handle());
  startup.signals().notify(waitset);
  dds::StatusCounts counts;
  bool found = false;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!found && !waitset.stopping() && std::chrono::steady_clock::now() < until) {
    waitset.wait(DDS_MSECS(100));
    reader.updateStatus(counts);
    reader.takeAll([&](const T& sample, const dds_sample_info_t& info) {
      if (!found && info.valid_data && accept(sample)) {
        print(sample);
        found = true;
      }
    });
  }
  return found;
}

/// The project's topics that other participants write, as discovery tells them (the probe
/// itself writes none in this mode).
void discover(dds::Participant& participant, double seconds) {
  dds::Entity reader(dds::check(
      dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
      "creating a reader of DCPSPublication"));
  std::set<std::string> topics;
  std::size_t publications = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    std::array<void*, 16> samples{};
    std::array<dds_sample_info_t, 16> infos{};
    const dds_return_t n =
        dds_take(reader.handle(), samples.data(), infos.data(), samples.size(), samples.size());
    for (dds_return_t i = 0; i < n; ++i) {
      const auto* endpoint = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      if (infos[i].valid_data && dds::projectTopicNamed(endpoint->topic_name) != nullptr) {
        topics.insert(endpoint->topic_name);
        ++publications;
      }
    }
    if (n > 0) dds_return_loan(reader.handle(), samples.data(), n);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::printf("publications=%zu\ntopics=", publications);
  for (const std::string& topic : topics) std::printf("%s ", topic.c_str());
  std::printf("\n");
}

/// Prints a CSV line for each sample of T of the crane for `seconds`, or until 3 s without
/// one after the first.
template <typename T, typename Print>
void printEach(dds::Participant& participant, const std::string& crane, service::Startup& startup,
               double seconds, const char* header, Print&& print) {
  dds::Reader<T> reader(participant, crane);
  dds::WaitSet waitset(participant);
  waitset.attach(reader.handle());
  startup.signals().notify(waitset);
  std::printf("%s\n", header);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  std::optional<std::chrono::steady_clock::time_point> last_sample;
  dds::StatusCounts counts;
  while (
      !waitset.stopping() && std::chrono::steady_clock::now() < until &&
      (!last_sample || std::chrono::steady_clock::now() - *last_sample < std::chrono::seconds(3))) {
    waitset.wait(DDS_MSECS(100));
    // Taken, the statuses (matched, liveliness) stop waking the waitset.
    reader.updateStatus(counts);
    reader.takeAll([&](const T& sample, const dds_sample_info_t& info) {
      if (!info.valid_data || crane != sample.crane_id) return;
      last_sample = std::chrono::steady_clock::now();
      print(sample);
    });
  }
}

void printImuBatches(dds::Participant& participant, const std::string& crane,
                     service::Startup& startup, double seconds) {
  printEach<monorail_ImuBatch>(
      participant, crane, startup, seconds,
      "sequence,flags,t_ns,dtheta_x,dtheta_y,dtheta_z,dv_x,dv_y,dv_z,taken_ns",
      [](const monorail_ImuBatch& batch) {
        const std::int64_t taken_ns = adapters::monotonicNow_ns();
        for (std::uint32_t i = 0; i < batch.samples._length; ++i) {
          const monorail_ImuIncrement& s = batch.samples._buffer[i];
          std::printf("%llu,%u,%lld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%lld\n",
                      static_cast<unsigned long long>(batch.sequence_number), batch.status_flags,
                      static_cast<long long>(s.t_ns), s.dtheta_rad[0], s.dtheta_rad[1],
                      s.dtheta_rad[2], s.dv_mps[0], s.dv_mps[1], s.dv_mps[2],
                      static_cast<long long>(taken_ns));
        }
      });
}

void printReads(dds::Participant& participant, const std::string& crane, service::Startup& startup,
                double seconds) {
  printEach<monorail_RfidRead>(
      participant, crane, startup, seconds, "sequence,t_ns,epc,antenna,rssi_dbm,taken_ns",
      [](const monorail_RfidRead& read) {
        std::printf("%llu,%lld,%s,%d,%g,%lld\n",
                    static_cast<unsigned long long>(read.sequence_number),
                    static_cast<long long>(read.t_ns), read.epc, static_cast<int>(read.antenna),
                    read.rssi_dbm, static_cast<long long>(adapters::monotonicNow_ns()));
      });
}

void printPoses(dds::Participant& participant, const std::string& crane, service::Startup& startup,
                double seconds) {
  printEach<monorail_FusedPose>(participant, crane, startup, seconds,
                                "t_ns,chainage_m,sigma_chainage_m,speed_mps,protection_level_m",
                                [](const monorail_FusedPose& pose) {
                                  std::printf("%lld,%.17g,%.9g,%.9g,%.9g\n",
                                              static_cast<long long>(pose.t_ns), pose.chainage_m,
                                              pose.sigma_chainage_m, pose.speed_mps,
                                              pose.protection_level_m);
                                });
}

/// Batches of ten samples, numbered 1..count, written at once: a producer far faster than
/// its reader.
void floodImu(dds::Participant& participant, const std::string& crane, int count) {
  dds::Writer<monorail_ImuBatch> writer(participant, crane);
  service::Status status(participant, "monorail-probe", crane);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (writer.matchedReaders() == 0 && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::vector<monorail_ImuIncrement> storage;
  monorail_ImuBatch batch{};
  std::string not_sent;
  for (int k = 1; k <= count; ++k) {
    std::vector<navigation::ImuSample> samples;
    for (int j = 0; j < 10; ++j) {
      samples.push_back(
          {(k * 10LL + j) * 10'000'000, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.098)});
    }
    dds::toDds(crane, static_cast<std::uint64_t>(k), samples, monorail_IMU_STATUS_OK, storage,
               batch);
    const std::uint64_t lost_before = status.samples_lost;
    status.send(writer, batch);
    if (status.samples_lost != lost_before) not_sent += std::to_string(k) + " ";
  }
  static_cast<void>(dds_wait_for_acks(writer.handle(), DDS_SECS(30)));
  std::printf("written=%llu\nlost=%llu\nnot_sent=%s\n",
              static_cast<unsigned long long>(status.samples_out),
              static_cast<unsigned long long>(status.samples_lost), not_sent.c_str());
}

/// The crane's batches through the services' reader, taken only after `hold_s`.
void holdImu(dds::Participant& participant, const std::string& crane, double hold_s) {
  dds::Reader<monorail_ImuBatch> reader(participant, crane);
  std::this_thread::sleep_for(std::chrono::duration<double>(hold_s));
  dds::StatusCounts counts;
  std::uint64_t taken = 0;
  std::uint64_t last = 0;
  std::string missing;
  auto last_sample = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - last_sample < std::chrono::seconds(3)) {
    reader.updateStatus(counts);
    const int n =
        reader.takeAll([&](const monorail_ImuBatch& batch, const dds_sample_info_t& info) {
          if (!info.valid_data) return;
          for (std::uint64_t k = last + 1; k < batch.sequence_number; ++k) {
            missing += std::to_string(k) + " ";
          }
          last = batch.sequence_number;
          ++taken;
        });
    if (n > 0) last_sample = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  reader.updateStatus(counts);
  std::printf("taken=%llu\nlast=%llu\nmissing=%s\nheld_back=%llu\n",
              static_cast<unsigned long long>(taken), static_cast<unsigned long long>(last),
              missing.c_str(), static_cast<unsigned long long>(counts.samples_rejected));
}

}  // namespace

int main(int argc, char** argv) {
  service::Startup startup("monorail-probe", "test probe on the bus");
  std::string mode;
  std::string service_name;
  double seconds = 10.0;
  double chainage_m = 10.0;
  unsigned long long min_rejected = 0;
  unsigned long long min_noticed = 0;
  unsigned long long min_in = 0;
  int count = 1000;
  CLI::App& app = startup.app();
  app.add_option("mode", mode,
                 "garbage-imu, garbage-rfid, garbage-pose, pose, status, advisory, discover, "
                 "imu-batches, poses, reads, flood-imu, hold-imu")
      ->required()
      ->check(CLI::IsMember({"garbage-imu", "garbage-rfid", "garbage-pose", "pose", "status",
                             "advisory", "discover", "imu-batches", "poses", "reads", "flood-imu",
                             "hold-imu"}));
  app.add_option("--count", count, "with flood-imu: how many batches")
      ->check(CLI::Range(1, 1'000'000));
  app.add_option("--service", service_name, "with status: whose");
  app.add_option("--seconds", seconds, "how long to wait")->check(CLI::Range(0.1, 600.0));
  app.add_option("--chainage", chainage_m, "with pose: where");
  app.add_option("--min-rejected", min_rejected, "with status: wait until it counts this many");
  app.add_option("--min-in", min_in, "with status: wait until it took this many samples");
  app.add_option("--min-noticed", min_noticed,
                 "with status: wait until deadlines missed and liveliness lost add up to this");
  if (!startup.start(argc, argv)) return startup.exitCode();
  const std::string crane = startup.settings().crane_id;
  bool found = true;
  const int code = startup.run([&](dds::Participant& participant) {
    if (mode == "garbage-imu") return garbageImu(participant, crane);
    if (mode == "garbage-rfid") return garbageRfid(participant, crane);
    if (mode == "garbage-pose") return garbagePose(participant, crane);
    if (mode == "pose")
      return publishAll(participant, crane, std::vector{plainPose(crane, chainage_m)});
    if (mode == "discover") return discover(participant, seconds);
    if (mode == "imu-batches") return printImuBatches(participant, crane, startup, seconds);
    if (mode == "poses") return printPoses(participant, crane, startup, seconds);
    if (mode == "reads") return printReads(participant, crane, startup, seconds);
    if (mode == "flood-imu") return floodImu(participant, crane, count);
    if (mode == "hold-imu") return holdImu(participant, crane, seconds);
    if (mode == "status") {
      found = waitFor<monorail_ServiceStatus>(
          participant, "", startup, seconds,
          [&](const monorail_ServiceStatus& s) {
            return service_name == s.service && crane == s.crane_id &&
                   s.samples_rejected >= min_rejected && s.samples_in >= min_in &&
                   s.deadlines_missed + s.liveliness_lost >= min_noticed;
          },
          [](const monorail_ServiceStatus& s) {
            std::printf(
                "state=%d\nsamples_in=%llu\nsamples_rejected=%llu\nsamples_lost=%llu\n"
                "deadlines_missed=%llu\nliveliness_lost=%llu\nlast_error=%s\n",
                static_cast<int>(s.state), static_cast<unsigned long long>(s.samples_in),
                static_cast<unsigned long long>(s.samples_rejected),
                static_cast<unsigned long long>(s.samples_lost),
                static_cast<unsigned long long>(s.deadlines_missed),
                static_cast<unsigned long long>(s.liveliness_lost), s.last_error);
          });
      return;
    }
    found = waitFor<monorail_StopAdvisory>(
        participant, crane, startup, seconds,
        [&](const monorail_StopAdvisory& a) { return crane == a.crane_id && a.target_id[0]; },
        [](const monorail_StopAdvisory& a) {
          std::printf("target_id=%s\nphase=%d\nadvised_speed_mps=%g\n", a.target_id,
                      static_cast<int>(a.phase), a.advised_speed_mps);
        });
  });
  return code != 0 ? code : found ? 0 : 4;
}
