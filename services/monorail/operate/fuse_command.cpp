// `monorail fuse`: IMU, RFID and drive files with the surveyed track to the fused solution
// along it.
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>

#include "../../common/service.hpp"
#include "checked_imu_stream.hpp"
#include "commands.hpp"
#include "monorail/adapters/csv.hpp"
#include "monorail/adapters/drive_csv.hpp"
#include "monorail/adapters/rfid_csv.hpp"
#include "monorail/adapters/track_files.hpp"
#include "monorail/navigation/track_navigator.hpp"

namespace monorail::tool {

namespace {

using navigation::Error;
using navigation::Result;

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
/// An empty field of the events file.
constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kFusedCsvHeader =
    "t,chainage_m,speed_mps,sigma_chainage_m,lat_deg,lon_deg,h_m";
constexpr const char* kEventsCsvHeader = "t,event,epc,chainage_m,innovation_m,sigma_m,nis";

struct FuseCounts {
  std::size_t updates = 0;
  std::size_t fixes_accepted = 0;
  std::size_t fixes_rejected = 0;
  std::size_t missed_tags = 0;
  std::size_t unknown_tags = 0;
};

/// The fused rows and, when asked for, the events: fixes accepted or rejected, missed and
/// unknown tags.
class FuseOutputs {
 public:
  static Result<FuseOutputs> create(const FuseOptions& options) {
    FuseOutputs outputs;
    auto fused = adapters::CsvFileWriter::create(options.out_path, kFusedCsvHeader);
    if (!fused) return fused.error();
    outputs.fused_ = std::move(fused).value();
    if (options.events_path) {
      auto events = adapters::CsvFileWriter::create(*options.events_path, kEventsCsvHeader);
      if (!events) return events.error();
      outputs.events_ = std::move(events).value();
    }
    return outputs;
  }

  void fused(const navigation::FusedState& state) {
    std::string& row = fused_->row();
    adapters::appendSecondsFromNanoseconds(row, state.t_ns);
    adapters::appendFields(row, {state.chainage_m, state.speed_mps, state.sigma_chainage_m,
                                 state.position.lat_rad * kDegPerRad,
                                 state.position.lon_rad * kDegPerRad, state.position.h_m});
    fused_->endRow();
    ++counts_.updates;
  }

  void fix(const navigation::FixRecord& record) {
    ++(record.record.accepted ? counts_.fixes_accepted : counts_.fixes_rejected);
    if (!record.record.accepted) {
      std::fprintf(stderr,
                   "monorail fuse: t = %.3f s: tag %s rejected: the navigation is %.3f m from "
                   "its surveyed chainage %.3f m, %.1f sigma\n",
                   navigation::secondsFromNanoseconds(record.applied_t_ns), record.fix.epc.c_str(),
                   record.record.innovation(0), record.fix.imu_chainage_m,
                   std::sqrt(record.record.normalised_innovation_squared));
    }
    if (!events_) return;
    const char* kind = record.reacquired        ? "fix-reacquired"
                       : record.record.accepted ? "fix-accepted"
                                                : "fix-rejected";
    event(record.fix.t_ns, kind, record.fix.epc, record.fix.imu_chainage_m,
          {record.record.innovation(0), record.fix.sigma_m,
           record.record.normalised_innovation_squared});
  }

  void rfid(const navigation::RfidEvent& rfid_event) {
    const bool missed = rfid_event.kind == navigation::RfidEvent::Kind::kMissedTag;
    ++(missed ? counts_.missed_tags : counts_.unknown_tags);
    std::fprintf(stderr, "monorail fuse: t = %.3f s: %s tag %s near chainage %.1f m\n",
                 navigation::secondsFromNanoseconds(rfid_event.t_ns), missed ? "missed" : "unknown",
                 rfid_event.epc.c_str(), rfid_event.chainage_m);
    if (!events_) return;
    event(rfid_event.t_ns, missed ? "tag-missed" : "tag-unknown", rfid_event.epc,
          rfid_event.chainage_m, {kNone, kNone, kNone});
  }

  Result<navigation::Success> close() {
    auto closed = fused_->close();
    if (events_) {
      auto events_closed = events_->close();
      if (closed && !events_closed) closed = events_closed;
    }
    return closed;
  }
  const FuseCounts& counts() const { return counts_; }

 private:
  void event(std::int64_t t_ns, const char* kind, const std::string& epc, double chainage_m,
             std::initializer_list<double> values) {
    std::string& row = events_->row();
    adapters::appendSecondsFromNanoseconds(row, t_ns);
    row += ',';
    row += kind;
    row += ',';
    row += epc;
    adapters::appendFields(row, {chainage_m});
    for (const double value : values) {
      row += ',';
      if (std::isfinite(value)) adapters::appendDouble(row, value);
    }
    events_->endRow();
  }

  std::unique_ptr<adapters::CsvFileWriter> fused_;
  std::unique_ptr<adapters::CsvFileWriter> events_;
  FuseCounts counts_;
};

/// The drive's readings up to `t_ns` to the navigator, before the sample of that time as the
/// simulated crane and reprocessing give them, from `drive` (none: no drive file).
Result<navigation::Success> takeDriveUntil(std::int64_t t_ns, adapters::DriveCsvReader* drive,
                                           std::optional<navigation::DriveReading>& next,
                                           navigation::TrackNavigator& navigator) {
  if (drive == nullptr) return navigation::Success{};
  while (true) {
    if (!next) {
      auto reading = drive->next();
      if (!reading) return reading.error();
      if (!reading.value()) return navigation::Success{};
      next = reading.value();
    }
    if (next->t_ns > t_ns) return navigation::Success{};
    navigator.addDrive(*next);
    next.reset();
  }
}

/// Feeds the IMU samples, the reads and the drive's readings, merged in time order (a read
/// follows the samples up to its time), to the navigator and its outputs to the files.
Result<navigation::Success> fuse(navigation::TrackNavigator& navigator, CheckedImuStream& imu,
                                 adapters::RfidCsvReader& rfid, adapters::DriveCsvReader* drive,
                                 FuseOutputs& outputs, double align_s) {
  auto read = rfid.next();
  std::optional<navigation::DriveReading> next_drive;
  while (true) {
    auto sample = imu.next();
    if (!sample) return sample.error();
    if (!sample.value()) break;
    while (read && read.value() && read.value()->t_ns < sample.value()->t_ns) {
      navigator.addRead(*read.value());
      read = rfid.next();
    }
    if (!read) return read.error();
    if (auto taken = takeDriveUntil(sample.value()->t_ns, drive, next_drive, navigator); !taken) {
      return taken.error();
    }
    auto fused = navigator.addImu(*sample.value());
    if (!fused) return Error{imu.where() + ": " + fused.error().message};
    if (fused.value()) outputs.fused(*fused.value());
    for (const navigation::FixRecord& record : navigator.takeFixRecords()) outputs.fix(record);
    for (const navigation::RfidEvent& event : navigator.takeRfidEvents()) outputs.rfid(event);
  }
  if (outputs.counts().updates == 0) {
    return Error{"the IMU file ends within the alignment window of the first " +
                 std::to_string(align_s) + " s"};
  }
  return navigation::Success{};
}

/// The crane's [navigation] from --config, as its services read it, or the template's
/// defaults; then each option given in place of its key.
Result<service::NavigationSettings> navigationOf(const FuseOptions& options) {
  service::NavigationSettings settings;
  if (options.config_path) {
    auto config = service::Config::load(*options.config_path);
    if (!config) return config.error();
    auto read = service::readNavigationSettings(config.value());
    if (!read) return Error{*options.config_path + ": " + read.error().message};
    settings = read.value();
  } else if (!options.track_path || !options.tags_path || !options.init_chainage_m) {
    return Error{"--track, --tags and --init-chainage are needed without --config"};
  }
  navigation::TrackNavigatorConfig& config = settings.navigator;
  if (options.track_path) settings.track_csv = *options.track_path;
  if (options.tags_path) settings.tags_csv = *options.tags_path;
  if (options.init_chainage_m) config.init_chainage_m = *options.init_chainage_m;
  if (options.align_s) config.align_s = *options.align_s;
  if (options.subsamples) config.subsamples = *options.subsamples;
  if (options.compensation) {
    auto named = service::compensationNamed(*options.compensation);
    if (!named) return Error{"--compensation: " + named.error().message};
    config.compensation = named.value();
  }
  if (auto valid = navigation::validate(config); !valid) return Error{"--" + valid.error().message};
  return settings;
}

Result<FuseCounts> run(const FuseOptions& options) {
  auto settings = navigationOf(options);
  if (!settings) return settings.error();
  const navigation::TrackNavigatorConfig& config = settings.value().navigator;
  auto map = adapters::loadTrackMap(settings.value().track_csv, settings.value().tags_csv);
  if (!map) return map.error();
  const double start = map.value().startChainage_m();
  const double end = map.value().endChainage_m();
  if (!(config.init_chainage_m >= start && config.init_chainage_m <= end)) {
    return Error{"the stand (--init-chainage or navigation.init_chainage_m): " +
                 std::to_string(config.init_chainage_m) + " m is off the track, which runs from " +
                 std::to_string(start) + " to " + std::to_string(end) + " m"};
  }
  auto imu_reader = adapters::ImuCsvReader::open(options.imu_path);
  if (!imu_reader) return imu_reader.error();
  CheckedImuStream imu(std::move(imu_reader).value());
  auto rfid = adapters::RfidCsvReader::open(options.rfid_path);
  if (!rfid) return rfid.error();
  std::optional<adapters::DriveCsvReader> drive;
  if (options.drive_path) {
    auto opened = adapters::DriveCsvReader::open(*options.drive_path);
    if (!opened) return opened.error();
    drive.emplace(std::move(opened).value());
  }
  auto outputs = FuseOutputs::create(options);
  if (!outputs) return outputs.error();
  navigation::TrackNavigator navigator(map.value(), config);
  auto fused = fuse(navigator, imu, rfid.value(), drive ? &*drive : nullptr, outputs.value(),
                    config.align_s);
  auto closed = outputs.value().close();
  if (fused && !closed) fused = closed.error();
  if (!fused) {
    // A half-written result is removed, so that it cannot be taken for one.
    std::remove(options.out_path.c_str());
    if (options.events_path) std::remove(options.events_path->c_str());
    return fused.error();
  }
  return outputs.value().counts();
}

}  // namespace

int runFuse(const FuseOptions& options) {
  const Result<FuseCounts> counts = run(options);
  if (!counts) {
    std::fprintf(stderr, "monorail fuse: %s\n", counts.error().message.c_str());
    return kExitBadInput;
  }
  const FuseCounts& c = counts.value();
  std::printf(
      "monorail fuse: %zu updates written to %s; tag fixes %zu accepted, %zu rejected; %zu "
      "missed and %zu unknown tags\n",
      c.updates, options.out_path.c_str(), c.fixes_accepted, c.fixes_rejected, c.missed_tags,
      c.unknown_tags);
  return kExitOk;
}

}  // namespace monorail::tool
