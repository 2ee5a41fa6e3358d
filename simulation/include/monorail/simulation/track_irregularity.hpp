#pragma once
// Vertical irregularity of a suspended monorail track as a function of chainage.
//
// The paper's Eq. 8 is the time-domain form, at speed u, of the spatial first-order filter
//   dz/ds = -2 pi n00 z + 2 pi n0 sqrt(Gq(n0)) w(s)
// (GB/T 7031 road model; n0 = 0.1 1/m the reference, n00 = 0.011 1/m the lower cut-off
// spatial frequency, w unit white noise in s). With s = u t it reads
//   dz/dt = 2 pi [n0 sqrt(Gq(n0) u) w(t) - f0 z],   f0 = n00 u,
// whose one-sided spatial spectrum is Gq(n) = Gq(n0) n0^2 / (n^2 + n00^2) when w is scaled so
// that Gq(n0) is the one-sided density at n0 (ISO 8608); the stationary variance is then
// pi n0^2 Gq(n0) / (2 n00): sigma = 0.153 m for level 6. The track is a fixed object, so the
// profile is drawn once along the chainage and every pass of the crane meets the same bumps.
//
// A suspended I-beam track adds to this what the road model lacks:
// - beam joints every beam length, where the ends of two beams meet with a V-shaped gap: a
//   dip of `joint_depth_m` over `joint_width_m`;
// - the chains every `suspension_spacing_m` hold the beam up, and it sags between them under
//   the crane: a rise and fall of `suspension_sag_m`, (1 - cos) shaped, lowest mid-span.
#include <cstdint>
#include <vector>

#include "monorail/navigation/result.hpp"

namespace monorail::simulation {

/// The eight levels of the paper's Table 2: Gq(n0) = 16 * 4^(level-1) * 1e-6 m^3.
double roughnessCoefficient_m3(int level);

struct TrackIrregularityConfig {
  int roughness_level = 6;                 ///< Table 2 level, 1..8
  double reference_frequency_per_m = 0.1;  ///< n0, 1/m
  double cutoff_frequency_per_m = 0.011;   ///< n00, 1/m: corner of the spectrum
  double grid_step_m = 0.01;               ///< profile resolution along the chainage
  /// Beam joints. A DC280-class track uses 3 m I140 beams; the V-gap is assumed 3 mm deep over
  /// 60 mm (clamped joint plates keep it small).
  double beam_length_m = 3.0;
  double joint_depth_m = 0.003;
  double joint_width_m = 0.06;
  /// Chain suspension every 3 m (one per beam is the rule in Chinese mine practice, MT/T 883);
  /// the mid-span sag under the crane is assumed 4 mm.
  double suspension_spacing_m = 3.0;
  double suspension_sag_m = 0.004;
};

/// The crane's default track: level 6 as the paper chose, but with the spectrum's corner at
/// 0.05 1/m (20 m) instead of a road's 0.011 1/m (90 m): the chains are set to the surveyed
/// grade line at installation, which removes the longer waves. Only with that does the cab's
/// heave stay near the paper's range; with the road's corner it reaches -0.45..0.44 m.
TrackIrregularityConfig defaultVerticalTrack();
/// Lateral alignment: level 3 (sigma 9 mm), held by the guide wheels; no sag, small joints.
TrackIrregularityConfig defaultLateralTrack();

/// Checks every field; the error names the field and its allowed range.
navigation::Result<navigation::Success> validate(const TrackIrregularityConfig& config);

class TrackIrregularity {
 public:
  /// Draws the random part over [0, length_m] from the seed; config must be valid.
  TrackIrregularity(const TrackIrregularityConfig& config, double length_m, std::uint64_t seed);

  /// Vertical displacement of the running surface at chainage s, m (up positive), and its slope
  /// along the chainage; piecewise linear between grid points, zero outside [0, length].
  double height_m(double s_m) const;
  double slope(double s_m) const;
  /// Both at once, at the cost of one: the crane's dynamics take both at every wheel.
  struct Profile {
    double height_m;
    double slope;
  };
  Profile profile(double s_m) const;
  /// Only the random part (Eq. 8), for spectrum checks.
  double randomHeight_m(double s_m) const;

 private:
  double randomSlope(double s_m) const;
  Profile structural(double s_m) const;
  TrackIrregularityConfig config_;
  std::vector<double> profile_m_;
};

}  // namespace monorail::simulation
