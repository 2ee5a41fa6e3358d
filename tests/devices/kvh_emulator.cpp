// monorail-kvh-emulator: a KVH 1750 on a pseudo-terminal, for the serial IMU's tests. It plays
// an IMU file of the tools (monorail simulate's imu.csv) as KVH frames at the file's own rate,
// on the master side of a pseudo-terminal whose slave it links at --link (as udev links a
// device under /dev/serial/by-id), with the faults a line and a device have:
//   --garbage-every N   7 bytes of noise (a false header among them) after every N-th frame
//   --corrupt-every N   one bit flipped in every N-th frame
//   --drop-every N      every N-th frame never sent (its counter value is skipped)
//   --fault-at K        frame K reports its y gyro failed the built-in test
//   --reopen-at K       after frame K the device is unplugged for --closed-s seconds, and
//                       plugged in again on a new pseudo-terminal at the same link; it samples
//                       on meanwhile, so those frames are lost
// Like a device it writes whether anyone reads: a frame the line cannot take is lost. With
// --log FILE it writes each frame's index, its sample instant on CLOCK_MONOTONIC (the
// schedule's, exact, as a device's crystal would give it) and the time after its last byte
// went out (k,sampled_ns,written_ns), to judge the stamps and the latency against.
#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "monorail/adapters/devices/file_descriptor.hpp"
#include "monorail/adapters/devices/kvh1750.hpp"
#include "monorail/adapters/imu_csv.hpp"

namespace {

using namespace monorail;
namespace kvh1750 = adapters::kvh1750;

struct Options {
  std::string imu;
  std::string link;
  std::string log;
  std::string output = "increments";
  double speed = 1.0;
  double start_after_s = 1.0;
  long long start_at_ns = 0;
  int garbage_every = 0;
  int corrupt_every = 0;
  int drop_every = 0;
  long fault_at = -1;
  long reopen_at = -1;
  double closed_s = 1.0;
};

/// The device's end of the line: a pseudo-terminal's master, its slave linked at `link`.
class Line {
 public:
  explicit Line(std::string link) : link_(std::move(link)) {}
  ~Line() { unplug(); }
  bool plugIn() {
    int slave = -1;
    char name[64];
    if (openpty(&master_, &slave, name, nullptr, nullptr) != 0) return false;
    termios raw{};
    tcgetattr(slave, &raw);
    cfmakeraw(&raw);
    tcsetattr(slave, TCSANOW, &raw);
    close(slave);  // the reader opens it by the link
    fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
    std::error_code ignored;
    std::filesystem::remove(link_, ignored);
    std::filesystem::create_symlink(name, link_);
    return true;
  }
  void unplug() {
    if (master_ < 0) return;
    std::error_code ignored;
    std::filesystem::remove(link_, ignored);
    close(master_);
    master_ = -1;
  }
  /// False when the line could not take all of it.
  bool write(const std::uint8_t* bytes, std::size_t count) {
    return ::write(master_, bytes, count) == static_cast<ssize_t>(count);
  }

 private:
  std::string link_;
  int master_ = -1;
};

kvh1750::RawFrame frameOf(const navigation::ImuSample& sample, double period_s, bool rates) {
  kvh1750::RawFrame frame;
  for (int axis = 0; axis < 3; ++axis) {
    frame.gyro[axis] =
        static_cast<float>(rates ? sample.dtheta_b[axis] / period_s : sample.dtheta_b[axis]);
    frame.accel[axis] =
        static_cast<float>(rates ? sample.dv_b[axis] / period_s / 9.80665 : sample.dv_b[axis]);
  }
  return frame;
}

/// The whole file: its period is the interval of its first two samples.
std::optional<std::vector<navigation::ImuSample>> readAll(const std::string& path) {
  auto reader = adapters::ImuCsvReader::open(path);
  if (!reader) {
    std::fprintf(stderr, "%s\n", reader.error().message.c_str());
    return std::nullopt;
  }
  std::vector<navigation::ImuSample> samples;
  for (;;) {
    auto sample = reader.value().next();
    if (!sample) {
      std::fprintf(stderr, "%s\n", sample.error().message.c_str());
      return std::nullopt;
    }
    if (!sample.value()) break;
    samples.push_back(*sample.value());
  }
  if (samples.size() < 2) {
    std::fprintf(stderr, "%s: fewer than two samples\n", path.c_str());
    return std::nullopt;
  }
  return samples;
}

int play(const Options& options) {
  const auto samples = readAll(options.imu);
  if (!samples) return 2;
  const double period_s = ((*samples)[1].t_ns - (*samples)[0].t_ns) / 1e9;
  std::FILE* log = options.log.empty() ? nullptr : std::fopen(options.log.c_str(), "w");
  if (log != nullptr) std::fprintf(log, "k,sampled_ns,written_ns\n");
  Line line(options.link);
  if (!line.plugIn()) {
    std::perror("openpty");
    return 1;
  }
  // The first frame at --start-at (CLOCK_MONOTONIC, shared with the test's other devices), or
  // --start-after seconds from now.
  const std::int64_t start_ns =
      options.start_at_ns > 0
          ? options.start_at_ns
          : adapters::monotonicNow_ns() + std::llround(options.start_after_s * 1e9);
  long unsent = 0;
  std::int64_t plugged_in_ns = start_ns;
  for (std::size_t k = 0; k < samples->size(); ++k) {
    const navigation::ImuSample& sample = (*samples)[k];
    const auto due_ns =
        start_ns + static_cast<std::int64_t>((sample.t_ns - samples->front().t_ns) / options.speed);
    if (due_ns < plugged_in_ns) continue;  // sampled while unplugged: lost
    std::this_thread::sleep_until(
        std::chrono::steady_clock::time_point(std::chrono::nanoseconds(due_ns)));
    kvh1750::RawFrame frame = frameOf(sample, period_s, options.output == "rates");
    frame.sequence = static_cast<std::uint8_t>(k % kvh1750::kCounterModulus);
    const long index = static_cast<long>(k);
    if (index == options.fault_at) frame.status &= ~0x02;
    auto bytes = kvh1750::encode(frame);
    const bool drop = options.drop_every > 0 && (index + 1) % options.drop_every == 0;
    if (options.corrupt_every > 0 && (index + 1) % options.corrupt_every == 0) bytes[12] ^= 0x10;
    if (!drop && !line.write(bytes.data(), bytes.size())) ++unsent;
    if (!drop && log != nullptr) {
      std::fprintf(log, "%ld,%lld,%lld\n", index, static_cast<long long>(due_ns),
                   static_cast<long long>(adapters::monotonicNow_ns()));
    }
    if (options.garbage_every > 0 && (index + 1) % options.garbage_every == 0) {
      const std::uint8_t noise[] = {0x00, 0xFE, 0x81, 0xFF, 0x55, 0x42, 0x13};
      line.write(noise, sizeof noise);
    }
    if (index == options.reopen_at) {
      line.unplug();
      std::this_thread::sleep_for(std::chrono::duration<double>(options.closed_s));
      if (!line.plugIn()) return 1;
      plugged_in_ns = adapters::monotonicNow_ns();
    }
  }
  if (log != nullptr) std::fclose(log);
  // A moment for the reader to take the last frames before the line goes.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::fprintf(stderr, "monorail-kvh-emulator: %ld frames the line could not take\n", unsent);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  CLI::App app("a KVH 1750 on a pseudo-terminal, playing an IMU file");
  app.add_option("--imu", options.imu, "the IMU file (t,dtheta_x,...)")->required();
  app.add_option("--link", options.link, "where to link the pseudo-terminal's slave")->required();
  app.add_option("--log", options.log, "each frame's index and time written");
  app.add_option("--output", options.output, "increments or rates")
      ->check(CLI::IsMember({"increments", "rates"}));
  app.add_option("--speed", options.speed, "sensor seconds per second")
      ->check(CLI::Range(0.1, 10.0));
  app.add_option("--start-after", options.start_after_s, "seconds before the first frame");
  app.add_option("--start-at", options.start_at_ns, "the first frame's CLOCK_MONOTONIC time, ns");
  app.add_option("--garbage-every", options.garbage_every, "noise after every N-th frame");
  app.add_option("--corrupt-every", options.corrupt_every, "a bit flipped in every N-th frame");
  app.add_option("--drop-every", options.drop_every, "every N-th frame not sent");
  app.add_option("--fault-at", options.fault_at, "this frame's y gyro failed");
  app.add_option("--reopen-at", options.reopen_at, "unplugged after this frame");
  app.add_option("--closed-s", options.closed_s, "for this long");
  CLI11_PARSE(app, argc, argv);
  return play(options);
}
