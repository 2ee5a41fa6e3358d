// `monorail compare`: the errors of a navigation file against a truth file of the same frame,
// at the times both have.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "commands.hpp"
#include "monorail/adapters/nav_csv.hpp"
#include "monorail/navigation/earth.hpp"
#include "monorail/navigation/rotation.hpp"

namespace monorail::tool {

namespace {

using adapters::NavCsvReader;
using navigation::Error;
using navigation::Result;

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

struct RowError {
  double t_s = 0.0;
  double horizontal_m = 0.0;  ///< inertial files: the norm of x and y
  double vertical_m = 0.0;
  double velocity_mps = 0.0;
  double attitude_deg = 0.0;
};

RowError rowError(NavCsvReader::Frame frame, const NavCsvReader::Row& nav,
                  const NavCsvReader::Row& truth) {
  RowError error;
  error.t_s = navigation::secondsFromNanoseconds(nav.t_ns);
  const Eigen::Vector3d delta = nav.position - truth.position;
  if (frame == NavCsvReader::Frame::kEarth) {
    const double lat_rad = truth.position.x() * kRadPerDeg;
    const double h_m = truth.position.z();
    const double north_m = delta.x() * kRadPerDeg * (navigation::meridianRadius_m(lat_rad) + h_m);
    const double east_m = delta.y() * kRadPerDeg *
                          (navigation::primeVerticalRadius_m(lat_rad) + h_m) * std::cos(lat_rad);
    error.horizontal_m = std::hypot(north_m, east_m);
  } else {
    error.horizontal_m = std::hypot(delta.x(), delta.y());
  }
  error.vertical_m = std::abs(delta.z());
  error.velocity_mps = (nav.velocity - truth.velocity).norm();
  error.attitude_deg =
      navigation::rotationVectorFromQuaternion(truth.q_nb.conjugate() * nav.q_nb).norm() *
      kDegPerRad;
  return error;
}

struct Comparison {
  std::size_t rows = 0;
  RowError first;
  RowError last;
  RowError max;
};

Result<Comparison> compare(NavCsvReader& nav, NavCsvReader& truth) {
  Comparison comparison;
  auto truth_row = truth.next();
  while (true) {
    auto nav_row = nav.next();
    if (!nav_row) return nav_row.error();
    if (!nav_row.value()) break;
    // Both files are in time order: advance the truth to the navigation row's time.
    while (truth_row && truth_row.value() && truth_row.value()->t_ns < nav_row.value()->t_ns) {
      truth_row = truth.next();
    }
    if (!truth_row) return truth_row.error();
    if (!truth_row.value()) break;
    if (truth_row.value()->t_ns != nav_row.value()->t_ns) continue;
    const RowError error = rowError(nav.frame(), *nav_row.value(), *truth_row.value());
    if (comparison.rows++ == 0) comparison.first = error;
    comparison.last = error;
    comparison.max.horizontal_m = std::max(comparison.max.horizontal_m, error.horizontal_m);
    comparison.max.vertical_m = std::max(comparison.max.vertical_m, error.vertical_m);
    comparison.max.velocity_mps = std::max(comparison.max.velocity_mps, error.velocity_mps);
    comparison.max.attitude_deg = std::max(comparison.max.attitude_deg, error.attitude_deg);
  }
  if (comparison.rows == 0) {
    return Error{"no time of the navigation file is in the truth file"};
  }
  return comparison;
}

void printError(const char* label, const RowError& error) {
  std::printf("%-6s horizontal %.6g m, vertical %.6g m, velocity %.6g m/s, attitude %.6g deg\n",
              label, error.horizontal_m, error.vertical_m, error.velocity_mps, error.attitude_deg);
}

}  // namespace

int runCompare(const CompareOptions& options) {
  auto nav = NavCsvReader::open(options.nav_path);
  auto truth = NavCsvReader::open(options.truth_path);
  Result<Comparison> comparison = Error{};
  if (!nav) {
    comparison = nav.error();
  } else if (!truth) {
    comparison = truth.error();
  } else if (nav.value().frame() != truth.value().frame()) {
    comparison =
        Error{options.nav_path + " and " + options.truth_path + " are of different frames"};
  } else {
    comparison = compare(nav.value(), truth.value());
  }
  if (!comparison) {
    std::fprintf(stderr, "monorail compare: %s\n", comparison.error().message.c_str());
    return kExitBadInput;
  }
  const Comparison& c = comparison.value();
  std::printf("compared %zu rows from t = %.9g s to t = %.9g s\n", c.rows, c.first.t_s, c.last.t_s);
  printError("final:", c.last);
  printError("max:", c.max);
  return kExitOk;
}

}  // namespace monorail::tool
