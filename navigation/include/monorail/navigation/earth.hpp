#pragma once
// WGS-84 Earth model in the local-level East-North-Up navigation frame.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace monorail::navigation {

/// Geodetic position on the WGS-84 ellipsoid.
struct Geodetic {
  double lat_rad = 0.0;  ///< geodetic latitude, rad, north positive
  double lon_rad = 0.0;  ///< longitude, rad, east positive
  double h_m = 0.0;      ///< height above the ellipsoid, m
};
/// Its state, for a checkpoint (state_archive.hpp).
template <typename Archive>
void archive(Archive& a, Geodetic& g) {
  a(g.lat_rad, g.lon_rad, g.h_m);
}

namespace wgs84 {
inline constexpr double kSemiMajorAxis_m = 6378137.0;
inline constexpr double kFlattening = 1.0 / 298.257223563;
inline constexpr double kEccentricitySquared = kFlattening * (2.0 - kFlattening);
inline constexpr double kEarthRate_radps = 7.292115e-5;
/// Normal gravity on the equator and Somigliana's constant k = (b*gamma_p)/(a*gamma_e) - 1
/// (NIMA TR8350.2, 3rd ed., eq. 4-1).
inline constexpr double kEquatorialGravity_mps2 = 9.7803253359;
inline constexpr double kSomiglianaConstant = 0.00193185265241;
/// m = omega^2 a^2 b / GM, used in the height correction of normal gravity (TR8350.2 eq. 4-3).
inline constexpr double kGravityRatioM = 0.00344978650684;
}  // namespace wgs84

/// Standard gravity (CGPM 1901): the g of a datasheet's micro-g and of a pendulum's restoring
/// force, where normal gravity's few parts in a thousand do not matter.
inline constexpr double kStandardGravity_mps2 = 9.80665;

/// The latitude terms every Earth quantity is built from, each computed once: the strapdown
/// needs them at every update.
struct LatitudeTerms {
  double sin_lat;
  double cos_lat;
  double w;       ///< 1 - e^2 sin^2(lat)
  double sqrt_w;  ///< sqrt(w)

  explicit LatitudeTerms(double lat_rad);
  LatitudeTerms(double sin_lat, double cos_lat);
  /// The terms at lat + delta without new sine and cosine (the step of one update is tiny).
  LatitudeTerms shiftedBy(double delta_lat_rad) const;
  double meridianRadius() const;
  double primeVerticalRadius() const;
  double normalGravity(double h_m) const;
};

/// Meridian radius of curvature R_M, m.
double meridianRadius_m(double lat_rad);
/// Prime-vertical radius of curvature R_N, m.
double primeVerticalRadius_m(double lat_rad);
/// Normal gravity magnitude at latitude and height: Somigliana's formula with the second-order
/// height correction of TR8350.2 eq. 4-3.
double normalGravity_mps2(double lat_rad, double h_m);

/// The Earth-dependent quantities of one strapdown update, in the n frame (ENU).
struct EarthQuantities {
  double meridian_radius_m = 0.0;                        ///< R_M
  double prime_vertical_radius_m = 0.0;                  ///< R_N
  Eigen::Vector3d omega_ie_n = Eigen::Vector3d::Zero();  ///< Earth rate, rad/s
  Eigen::Vector3d omega_en_n = Eigen::Vector3d::Zero();  ///< transport rate, rad/s
  Eigen::Vector3d g_n = Eigen::Vector3d::Zero();         ///< normal gravity vector, m/s^2
  double tan_lat = 0.0;
  double cos_lat = 1.0;
  Eigen::Vector3d omegaIn_n() const { return omega_ie_n + omega_en_n; }
};

EarthQuantities earthQuantities(const Geodetic& position, const Eigen::Vector3d& v_n);
EarthQuantities earthQuantities(const LatitudeTerms& terms, double h_m, const Eigen::Vector3d& v_n);

/// Rate of change of latitude, longitude and height for a velocity in ENU.
Eigen::Vector3d geodeticRate(const Geodetic& position, const Eigen::Vector3d& v_n);
Eigen::Vector3d geodeticRate(const LatitudeTerms& terms, double h_m, const Eigen::Vector3d& v_n);

/// Earth-centred, Earth-fixed position of a geodetic one, m.
Eigen::Vector3d ecefFromGeodetic(const Geodetic& position);
/// Geodetic position of an ECEF one (fixed-point iteration, exact to rounding near the surface).
Geodetic geodeticFromEcef(const Eigen::Vector3d& r_e);
/// Columns East, North, Up of the local frame at `position`, in ECEF: C_en.
Eigen::Matrix3d ecefFromEnu(const Geodetic& position);

/// A fixed local East-North-Up frame at an origin, for survey-sized distances.
class LocalFrame {
 public:
  explicit LocalFrame(const Geodetic& origin);
  Eigen::Vector3d enu(const Geodetic& position) const;
  Geodetic geodetic(const Eigen::Vector3d& enu_m) const;
  const Geodetic& origin() const { return origin_; }
  /// C_ea: the frame's axes in ECEF.
  const Eigen::Matrix3d& ecefFromLocal() const { return ecef_from_local_; }

 private:
  Geodetic origin_;
  Eigen::Vector3d origin_ecef_;
  Eigen::Matrix3d ecef_from_local_;
};

}  // namespace monorail::navigation
