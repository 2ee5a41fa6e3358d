#include "monorail/core/earth.hpp"

#include <cmath>

namespace monorail::core {

LatitudeTerms::LatitudeTerms(double lat_rad)
    : LatitudeTerms(std::sin(lat_rad), std::cos(lat_rad)) {}

LatitudeTerms::LatitudeTerms(double sin_lat_in, double cos_lat_in)
    : sin_lat(sin_lat_in),
      cos_lat(cos_lat_in),
      w(1.0 - wgs84::kEccentricitySquared * sin_lat * sin_lat),
      sqrt_w(std::sqrt(w)) {}

LatitudeTerms LatitudeTerms::shiftedBy(double delta_lat_rad) const {
  // Angle addition with the series of sin and cos of the small step: exact to double rounding
  // for |delta| < 1e-4 rad, the fallback beyond.
  if (std::abs(delta_lat_rad) > 1e-4) {
    return LatitudeTerms(std::asin(sin_lat) + delta_lat_rad);
  }
  const double d2 = delta_lat_rad * delta_lat_rad;
  const double sin_d = delta_lat_rad * (1.0 - d2 / 6.0);
  const double cos_d = 1.0 - d2 / 2.0 + d2 * d2 / 24.0;
  return LatitudeTerms(sin_lat * cos_d + cos_lat * sin_d, cos_lat * cos_d - sin_lat * sin_d);
}

double LatitudeTerms::meridianRadius() const {
  return wgs84::kSemiMajorAxis_m * (1.0 - wgs84::kEccentricitySquared) / (w * sqrt_w);
}

double LatitudeTerms::primeVerticalRadius() const {
  return wgs84::kSemiMajorAxis_m / sqrt_w;
}

double LatitudeTerms::normalGravity(double h_m) const {
  const double sin2 = sin_lat * sin_lat;
  const double on_ellipsoid =
      wgs84::kEquatorialGravity_mps2 * (1.0 + wgs84::kSomiglianaConstant * sin2) / sqrt_w;
  const double a = wgs84::kSemiMajorAxis_m;
  const double f = wgs84::kFlattening;
  const double height_factor = 1.0 -
                               2.0 / a * (1.0 + f + wgs84::kGravityRatioM - 2.0 * f * sin2) * h_m +
                               3.0 * h_m * h_m / (a * a);
  return on_ellipsoid * height_factor;
}

double meridianRadius_m(double lat_rad) {
  return LatitudeTerms(lat_rad).meridianRadius();
}

double primeVerticalRadius_m(double lat_rad) {
  return LatitudeTerms(lat_rad).primeVerticalRadius();
}

double normalGravity_mps2(double lat_rad, double h_m) {
  return LatitudeTerms(lat_rad).normalGravity(h_m);
}

EarthQuantities earthQuantities(const Geodetic& position, const Eigen::Vector3d& v_n) {
  return earthQuantities(LatitudeTerms(position.lat_rad), position.h_m, v_n);
}

EarthQuantities earthQuantities(const LatitudeTerms& terms, double h_m,
                                const Eigen::Vector3d& v_n) {
  EarthQuantities earth;
  earth.tan_lat = terms.sin_lat / terms.cos_lat;
  earth.cos_lat = terms.cos_lat;
  earth.meridian_radius_m = terms.meridianRadius();
  earth.prime_vertical_radius_m = terms.primeVerticalRadius();
  const double rm_h = earth.meridian_radius_m + h_m;
  const double rn_h = earth.prime_vertical_radius_m + h_m;
  earth.omega_ie_n = {0.0, wgs84::kEarthRate_radps * terms.cos_lat,
                      wgs84::kEarthRate_radps * terms.sin_lat};
  // Transport rate of the ENU frame (Titterton & Weston, eq. 3.72 in ENU axes).
  earth.omega_en_n = {-v_n.y() / rm_h, v_n.x() / rn_h, v_n.x() * earth.tan_lat / rn_h};
  earth.g_n = {0.0, 0.0, -terms.normalGravity(h_m)};
  return earth;
}

Eigen::Vector3d geodeticRate(const Geodetic& position, const Eigen::Vector3d& v_n) {
  return geodeticRate(LatitudeTerms(position.lat_rad), position.h_m, v_n);
}

Eigen::Vector3d geodeticRate(const LatitudeTerms& terms, double h_m, const Eigen::Vector3d& v_n) {
  const double rm_h = terms.meridianRadius() + h_m;
  const double rn_h = terms.primeVerticalRadius() + h_m;
  return {v_n.y() / rm_h, v_n.x() / (rn_h * terms.cos_lat), v_n.z()};
}

}  // namespace monorail::core
