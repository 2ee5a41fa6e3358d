#include "monorail/navigation/earth.hpp"

#include <cmath>

namespace monorail::navigation {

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

Eigen::Vector3d ecefFromGeodetic(const Geodetic& position) {
  const double n = primeVerticalRadius_m(position.lat_rad);
  const double cl = std::cos(position.lat_rad);
  return {(n + position.h_m) * cl * std::cos(position.lon_rad),
          (n + position.h_m) * cl * std::sin(position.lon_rad),
          (n * (1.0 - wgs84::kEccentricitySquared) + position.h_m) * std::sin(position.lat_rad)};
}

Geodetic geodeticFromEcef(const Eigen::Vector3d& r) {
  const double e2 = wgs84::kEccentricitySquared;
  const double radial = std::hypot(r.x(), r.y());
  Geodetic out;
  out.lon_rad = std::atan2(r.y(), r.x());
  // Fixed-point iteration on latitude (Heiskanen & Moritz 5-41): converges to rounding in a
  // few steps near the surface.
  double lat = std::atan2(r.z(), radial * (1.0 - e2));
  for (int iteration = 0; iteration < 6; ++iteration) {
    const double n = primeVerticalRadius_m(lat);
    const double h = radial / std::cos(lat) - n;
    lat = std::atan2(r.z(), radial * (1.0 - e2 * n / (n + h)));
  }
  out.lat_rad = lat;
  out.h_m = radial / std::cos(lat) - primeVerticalRadius_m(lat);
  return out;
}

Eigen::Matrix3d ecefFromEnu(const Geodetic& position) {
  const double sl = std::sin(position.lat_rad);
  const double cl = std::cos(position.lat_rad);
  const double so = std::sin(position.lon_rad);
  const double co = std::cos(position.lon_rad);
  Eigen::Matrix3d c;
  c << -so, -sl * co, cl * co, co, -sl * so, cl * so, 0.0, cl, sl;
  return c;
}

LocalFrame::LocalFrame(const Geodetic& origin)
    : origin_(origin),
      origin_ecef_(ecefFromGeodetic(origin)),
      ecef_from_local_(ecefFromEnu(origin)) {}

Eigen::Vector3d LocalFrame::enu(const Geodetic& position) const {
  return ecef_from_local_.transpose() * (ecefFromGeodetic(position) - origin_ecef_);
}

Geodetic LocalFrame::geodetic(const Eigen::Vector3d& enu_m) const {
  return geodeticFromEcef(origin_ecef_ + ecef_from_local_ * enu_m);
}

}  // namespace monorail::navigation
