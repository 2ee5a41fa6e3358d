// `monorail sins`: IMU file to navigation file, optionally aligning first.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "checked_imu_stream.hpp"
#include "commands.hpp"
#include "monorail/adapters/imu_csv.hpp"
#include "monorail/adapters/nav_csv.hpp"
#include "monorail/navigation/alignment.hpp"
#include "monorail/navigation/strapdown.hpp"

namespace monorail::tool {

namespace {

using navigation::Error;
using navigation::Result;

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kUnitNormTolerance = 1e-6;

Result<navigation::Success> validate(const SinsOptions& options) {
  const bool earth = options.frame == "earth";
  if (earth && !options.init_lla) {
    return Error{"--init-lla: required with --frame earth"};
  }
  if (!earth && options.init_lla) {
    return Error{"--init-lla: only with --frame earth"};
  }
  if (!earth && options.align_s) {
    return Error{"--align: only with --frame earth (alignment needs gravity and Earth rate)"};
  }
  if (!options.init_quat && !options.align_s) {
    return Error{"give --init-quat or --align"};
  }
  if (options.init_quat) {
    const auto& q = *options.init_quat;
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!std::isfinite(norm) || std::abs(norm - 1.0) > kUnitNormTolerance) {
      return Error{"--init-quat: expected a unit quaternion w,x,y,z (norm within 1e-6 of 1)"};
    }
  }
  if (options.init_lla) {
    const auto& lla = *options.init_lla;
    if (!(std::abs(lla[0]) <= 90.0) || !(std::abs(lla[1]) <= 360.0) ||
        !(lla[2] >= -12000.0 && lla[2] <= 100000.0)) {
      return Error{
          "--init-lla: expected latitude in [-90, 90] deg, longitude in [-360, 360] deg "
          "and height in [-12000, 100000] m"};
    }
  }
  for (const double v : options.init_vel) {
    if (!std::isfinite(v)) {
      return Error{"--init-vel: expected three finite numbers in m/s"};
    }
  }
  if (options.align_s && !(*options.align_s > 0.0 && *options.align_s < 1e6)) {
    return Error{"--align: expected a window in (0, 1e6) s"};
  }
  return navigation::Success{};
}

Eigen::Vector3d toVector(const std::array<double, 3>& values) {
  return {values[0], values[1], values[2]};
}

/// Runs the strapdown over the pending samples, then the rest of the stream, writing a row per
/// update. Returns the number of updates.
template <typename Frame>
Result<std::size_t> navigate(navigation::Strapdown<Frame>& strapdown,
                             std::span<const navigation::ImuSample> pending,
                             CheckedImuStream& stream, adapters::NavCsvWriter& writer) {
  std::size_t updates = 0;
  const auto feed = [&](const navigation::ImuSample& sample) {
    if (const auto update = strapdown.push(sample)) {
      writer.write(update->state);
      ++updates;
    }
  };
  for (const navigation::ImuSample& sample : pending) {
    feed(sample);
  }
  while (true) {
    auto sample = stream.next();
    if (!sample) {
      return sample.error();
    }
    if (!sample.value()) {
      return updates;
    }
    feed(*sample.value());
  }
}

/// navigate(), then close the file; on any failure the half-written file is removed so that it
/// cannot be mistaken for a result.
template <typename Frame>
Result<std::size_t> navigateInto(navigation::Strapdown<Frame>& strapdown,
                                 std::span<const navigation::ImuSample> pending,
                                 CheckedImuStream& stream, adapters::NavCsvWriter& writer,
                                 const std::string& out_path) {
  Result<std::size_t> updates = navigate(strapdown, pending, stream, writer);
  Result<navigation::Success> closed = writer.close();
  if (updates && !closed) {
    updates = closed.error();
  }
  if (!updates) {
    std::remove(out_path.c_str());
  }
  return updates;
}

/// The first two samples: together they give the sample period, hence the start time.
Result<std::vector<navigation::ImuSample>> readFirstTwo(CheckedImuStream& stream,
                                                        const std::string& path) {
  std::vector<navigation::ImuSample> samples;
  while (samples.size() < 2) {
    auto sample = stream.next();
    if (!sample) {
      return sample.error();
    }
    if (!sample.value()) {
      return Error{path + ": expected at least two samples"};
    }
    samples.push_back(*sample.value());
  }
  return samples;
}

Result<std::size_t> runEarth(const SinsOptions& options, CheckedImuStream& stream,
                             std::vector<navigation::ImuSample> samples, std::int64_t start_ns) {
  const auto& lla = *options.init_lla;
  const navigation::Geodetic position{lla[0] * kRadPerDeg, lla[1] * kRadPerDeg, lla[2]};
  navigation::EarthNavState initial{start_ns, Eigen::Quaterniond::Identity(),
                                    toVector(options.init_vel), position};
  navigation::ImuCalibration calibration;
  std::size_t first_pending = 0;
  if (options.align_s) {
    const auto window_end_ns = start_ns + std::llround(*options.align_s * 1e9);
    while (samples.back().t_ns <= window_end_ns) {
      auto sample = stream.next();
      if (!sample) {
        return sample.error();
      }
      if (!sample.value()) {
        break;
      }
      samples.push_back(*sample.value());
    }
    const std::size_t window_size =
        samples.back().t_ns <= window_end_ns ? samples.size() : samples.size() - 1;
    navigation::AlignmentConfig config;
    config.position = position;
    config.subsamples = options.subsamples;
    const auto aligned =
        navigation::alignStationary(std::span(samples.data(), window_size), config);
    if (!aligned) {
      return Error{options.imu_path + ": alignment over the first " +
                   std::to_string(*options.align_s) + " s: " + aligned.error().message};
    }
    initial = aligned.value().state;
    calibration = aligned.value().estimated_biases;
    first_pending = aligned.value().samples_used;
  } else {
    const auto& q = *options.init_quat;
    initial.q_nb = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  }
  auto writer = adapters::NavCsvWriter::createEarth(options.out_path);
  if (!writer) {
    return writer.error();
  }
  navigation::Strapdown<navigation::EarthFrame> strapdown(options.subsamples, initial, calibration);
  return navigateInto(strapdown, std::span(samples).subspan(first_pending), stream, writer.value(),
                      options.out_path);
}

Result<std::size_t> runInertial(const SinsOptions& options, CheckedImuStream& stream,
                                const std::vector<navigation::ImuSample>& samples,
                                std::int64_t start_ns) {
  const auto& q = *options.init_quat;
  const navigation::InertialNavState initial{
      start_ns, Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized(), toVector(options.init_vel),
      Eigen::Vector3d::Zero()};
  auto writer = adapters::NavCsvWriter::createInertial(options.out_path);
  if (!writer) {
    return writer.error();
  }
  navigation::Strapdown<navigation::InertialFrame> strapdown(options.subsamples, initial);
  return navigateInto(strapdown, samples, stream, writer.value(), options.out_path);
}

Result<std::size_t> run(const SinsOptions& options) {
  if (auto valid = validate(options); !valid) {
    return valid.error();
  }
  auto reader = adapters::ImuCsvReader::open(options.imu_path);
  if (!reader) {
    return reader.error();
  }
  CheckedImuStream stream(std::move(reader).value());
  auto first = readFirstTwo(stream, options.imu_path);
  if (!first) {
    return first.error();
  }
  std::vector<navigation::ImuSample> samples = std::move(first).value();
  const std::int64_t start_ns = samples[0].t_ns - (samples[1].t_ns - samples[0].t_ns);
  if (options.frame == "earth") {
    return runEarth(options, stream, std::move(samples), start_ns);
  }
  return runInertial(options, stream, samples, start_ns);
}

}  // namespace

int runSins(const SinsOptions& options) {
  const Result<std::size_t> updates = run(options);
  if (!updates) {
    std::fprintf(stderr, "monorail sins: %s\n", updates.error().message.c_str());
    return kExitBadInput;
  }
  std::printf("monorail sins: %zu updates of %d sub-samples written to %s\n", updates.value(),
              options.subsamples, options.out_path.c_str());
  return kExitOk;
}

}  // namespace monorail::tool
