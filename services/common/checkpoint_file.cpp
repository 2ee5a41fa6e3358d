#include "checkpoint_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace monorail::service {

namespace {

std::string systemError(const std::string& what, const std::string& path) {
  return what + " " + path + ": " + std::strerror(errno);
}

/// When the host started, in seconds of the wall clock.
std::time_t bootTime_s() {
  timespec now{};
  timespec since_boot{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  ::clock_gettime(CLOCK_BOOTTIME, &since_boot);
  return now.tv_sec - since_boot.tv_sec;
}

/// Flushes a file or a folder to the disk.
bool sync(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return false;
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  return synced;
}

}  // namespace

CheckpointFile::CheckpointFile(std::string path)
    : path_(std::move(path)), writer_([this] { run(); }) {}

CheckpointFile::~CheckpointFile() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  writer_.join();
}

navigation::Result<std::optional<nodes::Checkpoint>> CheckpointFile::load() const {
  struct stat file {};
  if (::stat(path_.c_str(), &file) != 0) {
    if (errno == ENOENT) return std::optional<nodes::Checkpoint>{};
    return navigation::Error{systemError("cannot read", path_)};
  }
  // Sensor time is the IMU host's monotonic clock, which starts again with the host: a
  // checkpoint from before the boot holds times that the new clock has not reached.
  if (file.st_mtime < bootTime_s()) {
    return navigation::Error{path_ +
                             ": written before the host last started, when the sensor "
                             "clock started again"};
  }
  if (static_cast<std::uintmax_t>(file.st_size) > nodes::kMaxCheckpointBytes) {
    return navigation::Error{path_ + ": " + std::to_string(file.st_size) +
                             " bytes, more than a checkpoint's " +
                             std::to_string(nodes::kMaxCheckpointBytes)};
  }
  std::ifstream in(path_, std::ios::binary);
  if (!in) return navigation::Error{systemError("cannot read", path_)};
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in),
                                        std::istreambuf_iterator<char>()};
  auto checkpoint = nodes::decodeCheckpoint(bytes);
  if (!checkpoint) return navigation::Error{path_ + ": " + checkpoint.error().message};
  return std::optional<nodes::Checkpoint>(std::move(checkpoint).value());
}

void CheckpointFile::keep(std::vector<std::uint8_t> bytes) {
  {
    const std::lock_guard lock(mutex_);
    waiting_ = std::move(bytes);
  }
  wake_.notify_one();
}

std::string CheckpointFile::lastError() const {
  const std::lock_guard lock(mutex_);
  return last_error_;
}

void CheckpointFile::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stopping_ || waiting_.has_value(); });
    if (!waiting_) return;
    const std::vector<std::uint8_t> bytes = std::move(*waiting_);
    waiting_.reset();
    lock.unlock();
    auto written = write(bytes);
    lock.lock();
    last_error_ = written ? "" : written.error().message;
  }
}

navigation::Result<navigation::Success> CheckpointFile::write(
    const std::vector<std::uint8_t>& bytes) const {
  const std::string temporary = path_ + ".new";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out.flush()) return navigation::Error{systemError("cannot write", temporary)};
  }
  if (!sync(temporary, O_RDONLY)) return navigation::Error{systemError("cannot flush", temporary)};
  if (std::rename(temporary.c_str(), path_.c_str()) != 0) {
    return navigation::Error{systemError("cannot rename " + temporary + " to", path_)};
  }
  // The rename itself is on the disk once the folder is.
  const std::string folder = std::filesystem::path(path_).parent_path().string();
  if (!sync(folder.empty() ? "." : folder, O_RDONLY | O_DIRECTORY)) {
    return navigation::Error{systemError("cannot flush the folder of", path_)};
  }
  return navigation::Success{};
}

}  // namespace monorail::service
