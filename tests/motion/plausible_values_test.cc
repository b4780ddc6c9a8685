#include "motion/plausible_values.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>

#include "common/error.h"
#include "denoise/observation.h"
#include "test_support.h"

namespace mdvae {
namespace {

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PlausibleValues, CoordinatesBeyondOneKilometreAreRefusedWithTheirFrame) {
  auto joints = torch::zeros({4, 22, 3}, torch::kFloat64);
  EXPECT_NO_THROW(CheckCoordinatesWithinReach(joints, "joints", "a.npz"));
  joints[2][5][1] = -999.0;  // inside the bound
  EXPECT_NO_THROW(CheckCoordinatesWithinReach(joints, "joints", "a.npz"));
  joints[1][0][0] = std::numeric_limits<double>::quiet_NaN();  // left to the missing-joint logic
  EXPECT_NO_THROW(CheckCoordinatesWithinReach(joints, "joints", "a.npz"));
  joints[3][7][2] = 1500.0;
  EXPECT_EQ(MessageOf([&] { CheckCoordinatesWithinReach(joints, "joints", "a.npz"); }),
            "a.npz: 'joints' has a coordinate of 1500 m at frame 3, beyond 1 km: not a body's motion "
            "(check the units)");
}

TEST(PlausibleValues, BetasBeyondTenOrNonFiniteAreRefused) {
  EXPECT_NO_THROW(CheckBetasPlausible(torch::full({10}, 9.5), "betas", "b.npz"));
  EXPECT_NO_THROW(CheckBetasPlausible(torch::Tensor(), "betas", "b.npz"));
  auto betas = torch::zeros({10}, torch::kFloat64);
  betas[4] = -12.0;
  EXPECT_EQ(MessageOf([&] { CheckBetasPlausible(betas, "betas", "b.npz"); }),
            "b.npz: 'betas' entry 4 is -12: shape coefficients beyond +-10 are no body the model knows");
  betas[4] = std::numeric_limits<double>::infinity();
  EXPECT_NE(MessageOf([&] { CheckBetasPlausible(betas, "betas", "b.npz"); }).find("entry 4 is inf"),
            std::string::npos);
}

TEST(PlausibleValues, AnObservationInMillimetresIsRefusedOnRead) {
  // A clip exported in millimetres but read as metres: the reader names the file.
  Observation obs;
  obs.joints = torch::full({5, 22, 3}, 1200.0, torch::kFloat64);  // 1.2 m read as 1200 m
  obs.mask = torch::ones({5, 22}, torch::kBool);
  const std::string path = testing::TempDir() + "/millimetres.npz";
  WriteObservation(path, obs);
  const std::string message = MessageOf([&] { ReadObservation(path); });
  EXPECT_EQ(message.rfind(path + ": 'joints' has a coordinate of ", 0), 0u) << message;
  obs.joints = obs.joints / 1000.0;
  obs.betas = torch::full({10}, 30.0, torch::kFloat64);
  WriteObservation(path, obs);
  EXPECT_NE(MessageOf([&] { ReadObservation(path); }).find("'betas' entry 0 is 30"), std::string::npos);
}

}  // namespace
}  // namespace mdvae
