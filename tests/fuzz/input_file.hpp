#pragma once
// The fuzz targets' inputs as files: the readers of outside input take paths, as the tools
// and services do, so a target writes its input where the reader will open it.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace monorail::fuzz {

/// A file of this process's own, rewritten with each input.
inline std::string inputFile(const char* name, const std::uint8_t* data, std::size_t size) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("monorail-fuzz-" + std::to_string(::getpid()) + "-" + name))
                               .string();
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, file) != size) std::abort();
  std::fclose(file);
  return path;
}

}  // namespace monorail::fuzz
