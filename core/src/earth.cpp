#include "monorail/core/earth.hpp"

#include <cmath>

namespace monorail::core {

namespace {
double oneMinusESquaredSinSquared(double lat_rad) {
  const double s = std::sin(lat_rad);
  return 1.0 - wgs84::kEccentricitySquared * s * s;
}
}  // namespace

double meridianRadius_m(double lat_rad) {
  const double w = oneMinusESquaredSinSquared(lat_rad);
  return wgs84::kSemiMajorAxis_m * (1.0 - wgs84::kEccentricitySquared) / (w * std::sqrt(w));
}

double primeVerticalRadius_m(double lat_rad) {
  return wgs84::kSemiMajorAxis_m / std::sqrt(oneMinusESquaredSinSquared(lat_rad));
}

double normalGravity_mps2(double lat_rad, double h_m) {
  const double sin2 = std::sin(lat_rad) * std::sin(lat_rad);
  const double on_ellipsoid = wgs84::kEquatorialGravity_mps2 *
                              (1.0 + wgs84::kSomiglianaConstant * sin2) /
                              std::sqrt(oneMinusESquaredSinSquared(lat_rad));
  const double a = wgs84::kSemiMajorAxis_m;
  const double f = wgs84::kFlattening;
  const double height_factor = 1.0 -
                               2.0 / a * (1.0 + f + wgs84::kGravityRatioM - 2.0 * f * sin2) * h_m +
                               3.0 * h_m * h_m / (a * a);
  return on_ellipsoid * height_factor;
}

EarthQuantities earthQuantities(const Geodetic& position, const Eigen::Vector3d& v_n) {
  EarthQuantities earth;
  const double lat = position.lat_rad;
  earth.meridian_radius_m = meridianRadius_m(lat);
  earth.prime_vertical_radius_m = primeVerticalRadius_m(lat);
  const double rm_h = earth.meridian_radius_m + position.h_m;
  const double rn_h = earth.prime_vertical_radius_m + position.h_m;
  earth.omega_ie_n = {0.0, wgs84::kEarthRate_radps * std::cos(lat),
                      wgs84::kEarthRate_radps * std::sin(lat)};
  // Transport rate of the ENU frame (Titterton & Weston, eq. 3.72 in ENU axes).
  earth.omega_en_n = {-v_n.y() / rm_h, v_n.x() / rn_h, v_n.x() * std::tan(lat) / rn_h};
  earth.g_n = {0.0, 0.0, -normalGravity_mps2(lat, position.h_m)};
  return earth;
}

Eigen::Vector3d geodeticRate(const Geodetic& position, const Eigen::Vector3d& v_n) {
  const double rm_h = meridianRadius_m(position.lat_rad) + position.h_m;
  const double rn_h = primeVerticalRadius_m(position.lat_rad) + position.h_m;
  return {v_n.y() / rm_h, v_n.x() / (rn_h * std::cos(position.lat_rad)), v_n.z()};
}

}  // namespace monorail::core
