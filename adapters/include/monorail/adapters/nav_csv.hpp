#pragma once
// Navigation output files, one row per update, full double precision:
//   earth:    t,qw,qx,qy,qz,v_e,v_n,v_u,lat_deg,lon_deg,h_m
//   inertial: t,qw,qx,qy,qz,v_x,v_y,v_z,x_m,y_m,z_m
// q is q_nb (Hamilton, scalar first).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "monorail/adapters/csv.hpp"
#include "monorail/adapters/line_reader.hpp"
#include "monorail/navigation/result.hpp"
#include "monorail/navigation/strapdown.hpp"

namespace monorail::adapters {

inline constexpr const char* kEarthNavCsvHeader = "t,qw,qx,qy,qz,v_e,v_n,v_u,lat_deg,lon_deg,h_m";
inline constexpr const char* kInertialNavCsvHeader = "t,qw,qx,qy,qz,v_x,v_y,v_z,x_m,y_m,z_m";
/// The simulator's truth: an earth navigation row with chainage and speed after the time.
inline constexpr const char* kTruthCsvHeader =
    "t,chainage_m,speed_mps,qw,qx,qy,qz,lat_deg,lon_deg,h_m,v_e,v_n,v_u";

class NavCsvWriter {
 public:
  static navigation::Result<NavCsvWriter> createEarth(const std::string& path);
  static navigation::Result<NavCsvWriter> createInertial(const std::string& path);

  void write(const navigation::EarthNavState& state);
  void write(const navigation::InertialNavState& state);
  navigation::Result<navigation::Success> close() { return file_->close(); }

 private:
  static navigation::Result<NavCsvWriter> create(const std::string& path, const char* header);
  explicit NavCsvWriter(std::unique_ptr<CsvFileWriter> file) : file_(std::move(file)) {}
  std::unique_ptr<CsvFileWriter> file_;
};

/// Reads either kind of navigation file back, or the simulator's truth as an earth file; the
/// header says which.
class NavCsvReader {
 public:
  enum class Frame { kEarth, kInertial };
  /// One row; for earth files position is (lat_deg, lon_deg, h_m), else (x_m, y_m, z_m).
  struct Row {
    std::int64_t t_ns = 0;
    Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
  };

  static navigation::Result<NavCsvReader> open(const std::string& path);
  Frame frame() const { return frame_; }
  /// The next row, nullopt at the end, or an error naming file, line and column.
  navigation::Result<std::optional<Row>> next();

 private:
  NavCsvReader(LineReader lines, Frame frame, bool truth)
      : lines_(std::move(lines)), frame_(frame), truth_(truth) {}
  std::string where() const;
  LineReader lines_;
  Frame frame_;
  bool truth_;  ///< two more columns, chainage and speed, after the time
};

}  // namespace monorail::adapters
