#include "motion/mirror_state.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "motion/canonical_frame.h"
#include "motion/motion_state.h"
#include "motion/motion_test_helpers.h"
#include "motion/windows.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

using testing::MaxAbsDiff;
using testing::RandomSequence;

// The tiny model made left-right symmetric: centre joints at x = 0, each right joint (and its
// shape directions) the mirror image of its left twin, as data/body/neutral.npz is.
BodyModelData SymmetricBodyModelData() {
  BodyModelData d = testing::TinyBodyModelData(4);
  const auto& twin = MirrorJointTwins();
  const torch::Tensor m = torch::tensor({-1.0, 1.0, 1.0}, torch::kFloat64);
  // SMPL's rest frame has x to the body's left, so left joints (1, 4, ...) get x > 0.
  for (int64_t j = 0; j < 22; ++j) {
    if (twin[j] == j) {
      d.v_template[j][0] = 0.0;
      d.shapedirs[j][0].zero_();
    } else if (j < twin[j]) {
      d.v_template[j][0] = std::abs(d.v_template[j][0].item<double>()) + 0.05;
      d.v_template[twin[j]] = d.v_template[j] * m;
      d.shapedirs[twin[j]] = d.shapedirs[j] * m.unsqueeze(1);
    }
  }
  d.v_template[23] = d.v_template[22] * m;  // the hands
  d.shapedirs[23] = d.shapedirs[22] * m.unsqueeze(1);
  return d;
}

TEST(MirrorStateTest, TwinsArePairsAndTheMapIsItsOwnInverse) {
  const auto& twin = MirrorJointTwins();
  int centre = 0;
  for (int64_t j = 0; j < 22; ++j) {
    EXPECT_EQ(twin[twin[j]], j);
    centre += twin[j] == j;
  }
  EXPECT_EQ(centre, 6);  // pelvis, three spine joints, neck, head
  EXPECT_EQ(twin[smpl_joint::kLWrist], smpl_joint::kRWrist);
  torch::manual_seed(3);
  const torch::Tensor x = torch::randn({2, 5, StateLayout::kDim}, torch::kFloat64);
  EXPECT_LT(MaxAbsDiff(MirrorStates(MirrorStates(x)), x), 1e-12);
  EXPECT_EQ(MirrorStates(x.to(torch::kFloat32)).scalar_type(), torch::kFloat32);
}

TEST(MirrorStateTest, MirroredRotationsPoseTheMirroredJointsOnASymmetricBody) {
  const BodyModel body(SymmetricBodyModelData(), torch::kFloat64);
  const MotionSequence s = RandomSequence(9, 30.0, 0, 41, 4);
  const torch::Tensor x = StateFromSequence(s, body, torch::kFloat64);
  const torch::Tensor y = MirrorStates(x);
  // A left wrist at +x comes back as the right wrist at -x.
  const auto joint = [](const torch::Tensor& state, int64_t j) {
    return StateLayout::kJoints.Of(state).reshape({-1, 22, 3}).select(1, j);
  };
  EXPECT_LT(MaxAbsDiff(joint(y, smpl_joint::kRWrist),
                       joint(x, smpl_joint::kLWrist) * torch::tensor({-1.0, 1.0, 1.0}, torch::kFloat64)),
            1e-12);
  // The mirrored rotations and trans, posed by the body, give the mirrored joint slots: the
  // mirrored state is a consistent state of the same body.
  const UnpackedState u = UnpackState(y);
  MotionSequence mirrored = s;
  mirrored.root_orient = u.root_orient;
  mirrored.pose_body = u.pose_body;
  mirrored.trans = u.trans;
  EXPECT_LT(MaxAbsDiff(StateFromSequence(mirrored, body, torch::kFloat64), y), 1e-8);
  // Mirroring changed the motion (the check above is not trivially met).
  EXPECT_GT(MaxAbsDiff(y, x), 1.0);
}

TEST(MirrorStateTest, AMirroredCanonicalWindowIsStillCanonical) {
  const BodyModel body(SymmetricBodyModelData(), torch::kFloat64);
  const torch::Tensor x = StateFromSequence(RandomSequence(12, 30.0, 0, 7, 4), body, torch::kFloat64);
  WindowOptions wo;
  wo.frames = 4;
  wo.stride = 4;
  const StateWindows w = MakeStateWindows(x, wo);
  const torch::Tensor first = MirrorStates(w.x).select(1, 0);
  for (const CanonicalTransform& t : CanonicalTransformsOfStates(first)) {
    EXPECT_NEAR(std::remainder(t.yaw, 2 * M_PI), 0.0, 1e-9);
    EXPECT_NEAR(t.origin[0], 0.0, 1e-9);
    EXPECT_NEAR(t.origin[1], 0.0, 1e-9);
  }
}

TEST(MirrorStateTest, RefusesStatesOfAnotherWidth) {
  EXPECT_THROW(MirrorStates(torch::zeros({3, 200})), Error);
  EXPECT_THROW(MirrorStates(torch::Tensor()), Error);
}

}  // namespace
}  // namespace mdvae
