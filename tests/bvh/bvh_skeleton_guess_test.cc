// Unit and up-axis heuristics on hand-built skeletons.
#include "bvh/bvh_skeleton_guess.h"

#include <gtest/gtest.h>

#include "bvh/bvh_reader.h"

namespace mdvae {
namespace {

// A stick figure: Hips at height `h/2` on axis `up` (0/1/2), a Head chain
// going up and a Foot chain going down, each h/2 long; a short arm sideways.
BvhClip StickFigure(double h, int up, double up_sign) {
  auto vec = [&](double along_up, double side) {
    double v[3] = {0, 0, 0};
    v[up] = along_up * up_sign;
    v[(up + 1) % 3] = side;
    return std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]);
  };
  // A Bandai-like fixed "Reference" root on the floor; Hips carry the motion.
  const std::string text =
      "HIERARCHY\nROOT Reference\n{\n OFFSET 0 0 0\n CHANNELS 0\n"
      "JOINT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n"
      " JOINT Neck\n {\n  OFFSET " + vec(0.3 * h, 0) + "\n  CHANNELS 0\n"
      "  JOINT Head\n  {\n   OFFSET " + vec(0.1 * h, 0) + "\n   CHANNELS 0\n"
      "   End Site\n   {\n    OFFSET " + vec(0.1 * h, 0) + "\n   }\n  }\n"
      "  JOINT Hand\n  {\n   OFFSET " + vec(0, 0.2 * h) + "\n   CHANNELS 0\n"
      "   End Site\n   {\n    OFFSET 0 0 0\n   }\n  }\n }\n"
      " JOINT Foot\n {\n  OFFSET " + vec(-0.5 * h, 0) + "\n  CHANNELS 0\n"
      "  End Site\n  {\n   OFFSET 0 0 0\n  }\n }\n}\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.1\n" +
      vec(0.5 * h, 0) + "\n" + vec(0.5 * h, 3 * h) + "\n";
  return ParseBvh(text, "stick.bvh");
}

TEST(BvhSkeletonGuessTest, UpAxisIsTheTallestAxisWithTheHeadAbove) {
  for (int up = 0; up < 3; ++up) {
    for (double sign : {1.0, -1.0}) {
      const BvhUpAxisGuess g = GuessBvhUpAxis(StickFigure(170, up, sign));
      EXPECT_EQ(g.axis, up) << "up " << up << " sign " << sign;
      EXPECT_EQ(g.sign, static_cast<int>(sign)) << "up " << up;
    }
  }
}

TEST(BvhSkeletonGuessTest, RootTravelDoesNotCountAsHeight) {
  // Frame 1 moves the Hips 3h sideways, away from the fixed root: the
  // joints' spread without the root stays h tall along `up`.
  const BvhUnitGuess g = GuessBvhUnit(StickFigure(170, 1, 1));
  EXPECT_NEAR(g.height, 170, 1e-6);
  EXPECT_EQ(g.unit, BvhUnit::kCentimetres);
}

TEST(BvhSkeletonGuessTest, UnitFromHeight) {
  EXPECT_EQ(GuessBvhUnit(StickFigure(1.75, 2, 1)).unit, BvhUnit::kMetres);
  EXPECT_EQ(GuessBvhUnit(StickFigure(1600, 1, 1)).unit, BvhUnit::kMillimetres);
  const BvhUnitGuess cmu = GuessBvhUnitFromHeight(30.0);  // 30 CMU units = 1.69 m
  EXPECT_EQ(cmu.unit, BvhUnit::kCmuUnits);
  EXPECT_DOUBLE_EQ(cmu.metres_per_unit, 0.056444);
  EXPECT_EQ(GuessBvhUnitFromHeight(160).metres_per_unit, 0.01);
  // 6 units: no candidate within a factor 2 of 1.7 m -> scaled to 1.7 m.
  const BvhUnitGuess odd = GuessBvhUnitFromHeight(6.0);
  EXPECT_EQ(odd.unit, BvhUnit::kUnknown);
  EXPECT_NEAR(odd.metres_per_unit, 1.7 / 6.0, 1e-12);
  EXPECT_EQ(GuessBvhUnitFromHeight(0.0).unit, BvhUnit::kUnknown);
  EXPECT_STREQ(BvhUnitName(BvhUnit::kCmuUnits), "cmu");
}

}  // namespace
}  // namespace mdvae
