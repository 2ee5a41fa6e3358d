// The inertial half's way back into step after a late correction.
#include "monorail/navigation/inertial_navigator.hpp"

#include <gtest/gtest.h>

#include "monorail/navigation/earth.hpp"

namespace monorail::navigation {
namespace {

EarthNavState stateAt(double lat_deg, double lon_deg, double yaw_rad, const Eigen::Vector3d& v) {
  EarthNavState state;
  state.position = {lat_deg * M_PI / 180.0, lon_deg * M_PI / 180.0, -300.0};
  state.q_nb = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  state.v_n = v;
  return state;
}

TEST(LateCorrection, MovesTheStateNowAsTheFusionMovedTheStateItAnswered) {
  const EarthNavState answered = stateAt(39.9, 116.3, 0.3, {2.0, 0.0, 0.0});
  EarthNavState corrected = answered;
  const Eigen::Vector3d moved_m(1.0, -2.0, 0.5);
  corrected.position = LocalFrame(answered.position).geodetic(moved_m);
  corrected.v_n += Eigen::Vector3d(0.1, -0.05, 0.0);
  corrected.q_nb =
      Eigen::Quaterniond(Eigen::AngleAxisd(1e-3, Eigen::Vector3d::UnitZ())) * answered.q_nb;
  // A second later the crane is 2 m on and has turned.
  const EarthNavState now = stateAt(39.90002, 116.3, 0.35, {2.0, 0.1, 0.0});

  const EarthNavState shifted = applyLateCorrection(now, answered, corrected);
  EXPECT_LT((LocalFrame(now.position).enu(shifted.position) - moved_m).norm(), 1e-6);
  EXPECT_LT((shifted.v_n - now.v_n - Eigen::Vector3d(0.1, -0.05, 0.0)).norm(), 1e-12);
  const Eigen::Quaterniond turn = shifted.q_nb * now.q_nb.conjugate();
  EXPECT_NEAR(Eigen::AngleAxisd(turn).angle(), 1e-3, 1e-12);
}

TEST(LateCorrection, NoCorrectionLeavesTheStateAlone) {
  const EarthNavState answered = stateAt(39.9, 116.3, 0.3, {2.0, 0.0, 0.0});
  const EarthNavState now = stateAt(39.90002, 116.3, 0.35, {2.0, 0.1, 0.0});
  const EarthNavState shifted = applyLateCorrection(now, answered, answered);
  EXPECT_LT(LocalFrame(now.position).enu(shifted.position).norm(), 1e-6);
  EXPECT_EQ(shifted.v_n, now.v_n);
  EXPECT_NEAR(shifted.q_nb.angularDistance(now.q_nb), 0.0, 1e-12);
}

}  // namespace
}  // namespace monorail::navigation
