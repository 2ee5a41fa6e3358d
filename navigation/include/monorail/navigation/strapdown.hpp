#pragma once
// The strapdown update as pure functions of (previous state, compensated increment), and an
// integrator that gathers N sub-samples per update.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>

#include "monorail/navigation/coning_sculling.hpp"
#include "monorail/navigation/earth.hpp"
#include "monorail/navigation/imu_calibration.hpp"
#include "monorail/navigation/imu_sample.hpp"
#include "monorail/navigation/interpolated_compensation.hpp"

namespace monorail::navigation {

/// Navigation state on the rotating Earth: n is local-level East-North-Up.
struct EarthNavState {
  std::int64_t t_ns = 0;                                     ///< sensor time, ns
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();  ///< rotates b to n
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();             ///< ENU velocity, m/s
  Geodetic position;
};
/// Its state, for a checkpoint (state_archive.hpp).
template <typename Archive>
void archive(Archive& a, EarthNavState& s) {
  a(s.t_ns, s.q_nb, s.v_n, s.position);
}

/// Navigation state in a non-rotating frame without gravity, for algorithm tests.
struct InertialNavState {
  std::int64_t t_ns = 0;                                     ///< ns
  Eigen::Quaterniond q_ib = Eigen::Quaterniond::Identity();  ///< rotates b to i
  Eigen::Vector3d v_i = Eigen::Vector3d::Zero();             ///< m/s
  Eigen::Vector3d p_i = Eigen::Vector3d::Zero();             ///< m
};

/// One update on the rotating Earth (Savage 1998; Qin, "Inertial Navigation", ch. 4):
/// Earth quantities at the interval midpoint, velocity with the navigation-frame rotation,
/// gravity and Coriolis, position by the trapezoid rule, attitude
/// q_nb(k) = q(-zeta) * q_nb(k-1) * q(phi).
EarthNavState propagateEarth(const EarthNavState& previous,
                             const CompensatedIncrement<double>& increment, std::int64_t t_end_ns);

/// One update in the inertial frame: no Earth rate, no gravity, Cartesian position.
InertialNavState propagateInertial(const InertialNavState& previous,
                                   const CompensatedIncrement<double>& increment,
                                   std::int64_t t_end_ns);

/// Selects the mechanisation of a Strapdown.
struct EarthFrame {
  using State = EarthNavState;
  static State propagate(const State& previous, const CompensatedIncrement<double>& increment,
                         std::int64_t t_end_ns) {
    return propagateEarth(previous, increment, t_end_ns);
  }
};
struct InertialFrame {
  using State = InertialNavState;
  static State propagate(const State& previous, const CompensatedIncrement<double>& increment,
                         std::int64_t t_end_ns) {
    return propagateInertial(previous, increment, t_end_ns);
  }
};

/// Selects the interpolated compensation (interpolated_compensation.hpp): an update every
/// sample, `lookahead` samples late.
struct InterpolatedCompensation {
  int lookahead = 3;
};

/// Gathers sub-samples, removes calibration terms, compensates coning and sculling and updates
/// the state every N samples, or with the interpolated compensation every sample. Samples must
/// already be checked (ImuSampleChecker): finite and with increasing time.
template <typename Frame>
class Strapdown {
 public:
  using State = typename Frame::State;
  struct Update {
    State state;
    CompensatedIncrement<double> increment;  ///< what the update integrated, for diagnosis
  };

  /// `initial.t_ns` is the start of the first sample's interval.
  Strapdown(int subsamples, const State& initial, const ImuCalibration& calibration = {})
      : subsamples_(subsamples),
        state_(initial),
        corrector_(calibration),
        last_sample_end_ns_(initial.t_ns) {}
  /// `initial.t_ns` is the end of the last history sample, or the start of the first sample.
  Strapdown(InterpolatedCompensation method, const State& initial,
            const ImuCalibration& calibration = {})
      : subsamples_(1),
        state_(initial),
        corrector_(calibration),
        last_sample_end_ns_(initial.t_ns),
        interpolator_(std::in_place, method.lookahead) {}

  /// With the interpolated compensation: a sample before the initial state, context only.
  void addHistory(const ImuSample& sample, double dt_s) {
    if (interpolator_) interpolator_->addHistory(corrector_.correct(sample, dt_s));
  }

  const State& state() const { return state_; }
  /// Replaces the state, e.g. after a filter's closed-loop correction. Pending sub-samples
  /// are kept: they belong to the update in progress.
  void setState(const State& state) { state_ = state; }
  void setCalibration(const ImuCalibration& calibration) { corrector_ = ImuCorrector(calibration); }

  /// Its state, for a checkpoint (state_archive.hpp): what the method (N, or the
  /// interpolation's lookahead) does not give.
  template <typename Archive>
  void archive(Archive& a) {
    a(state_, corrector_, last_sample_end_ns_, pending_, dtheta_, dv_);
    a.require(pending_ >= 0 && pending_ < subsamples_, "the strapdown's pending sub-samples");
    a.require(state_.t_ns <= last_sample_end_ns_ &&
                  timesWithin(state_.t_ns, last_sample_end_ns_, kStateSpan_ns),
              "the strapdown's times");
    if (interpolator_) {
      a(*interpolator_);
      a.require(interpolator_->timesWithin(state_.t_ns, kStateSpan_ns),
                "the interpolation's times, far from the state's");
    }
  }

  /// Adds one sample; returns the update when it completes a group of N.
  std::optional<Update> push(const ImuSample& sample) {
    const double dt_s = secondsFromNanoseconds(sample.t_ns - last_sample_end_ns_);
    last_sample_end_ns_ = sample.t_ns;
    const ImuSample corrected = corrector_.correct(sample, dt_s);
    if (interpolator_) return pushInterpolated(corrected);
    dtheta_[static_cast<std::size_t>(pending_)] = corrected.dtheta_b;
    dv_[static_cast<std::size_t>(pending_)] = corrected.dv_b;
    if (++pending_ < subsamples_) {
      return std::nullopt;
    }
    pending_ = 0;
    const auto count = static_cast<std::size_t>(subsamples_);
    Update update{State{}, compensate<double>(std::span(dtheta_.data(), count),
                                              std::span(dv_.data(), count))};
    state_ = Frame::propagate(state_, update.increment, sample.t_ns);
    update.state = state_;
    return update;
  }

 private:
  std::optional<Update> pushInterpolated(const ImuSample& corrected) {
    std::optional<Update> last;
    for (const auto& compensated : interpolator_->push(corrected)) {
      state_ = Frame::propagate(state_, compensated.increment, compensated.t_end_ns);
      last = Update{state_, compensated.increment};
    }
    return last;
  }

  int subsamples_;
  State state_;
  ImuCorrector corrector_;
  std::int64_t last_sample_end_ns_;
  int pending_ = 0;
  std::array<Eigen::Vector3d, kMaxSubsamples> dtheta_{};
  std::array<Eigen::Vector3d, kMaxSubsamples> dv_{};
  std::optional<InterpolatingCompensator> interpolator_;
};

}  // namespace monorail::navigation
