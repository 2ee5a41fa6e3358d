#pragma once
// Scratch files for adapter and CLI tests, removed when the test ends.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace monorail::testing {

class ScratchDirectory {
 public:
  ScratchDirectory() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("monorail-" + std::string(info->test_suite_name()) + "-" + info->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDirectory() { std::filesystem::remove_all(path_); }

  std::string file(const std::string& name, const std::string& contents) const {
    const std::string full = (path_ / name).string();
    std::ofstream(full, std::ios::binary) << contents;
    return full;
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace monorail::testing
