#include "study/study_method.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace mdvae {
namespace {

std::vector<std::string> Names(const std::vector<StudyMethod>& methods) {
  std::vector<std::string> out;
  for (const StudyMethod& m : methods) out.push_back(m.name);
  return out;
}

TEST(StudyMethods, BareNumbersContinueTheBudgetsOfTheMethodBefore) {
  const auto m = ParseStudyMethods("regression,optimize:1,3,10,finetune-clip:50,noisy", "--methods");
  EXPECT_EQ(Names(m), (std::vector<std::string>{"regression", "optimize:1", "optimize:3", "optimize:10",
                                                "finetune-clip:50", "noisy"}));
  EXPECT_EQ(m[2].kind, StudyMethodKind::kDenoise);
  EXPECT_EQ(m[2].mode, DenoiseMode::kOptimize);
  EXPECT_EQ(m[2].iterations, 3);
  EXPECT_EQ(m[4].mode, DenoiseMode::kFinetuneClip);
  EXPECT_EQ(m[5].kind, StudyMethodKind::kNoisyInput);
  // Without a budget, denoise's defaults.
  EXPECT_EQ(Names(ParseStudyMethods("optimize,finetune-clip", "m")),
            (std::vector<std::string>{"optimize:100", "finetune-clip:50"}));
}

TEST(StudyMethods, BaselinesExpandAndDuplicatesAreDropped) {
  const auto m = ParseStudyMethods("kalman,baselines", "--methods");
  EXPECT_EQ(Names(m), (std::vector<std::string>{"kalman", "gaussian", "savgol", "one-euro", "butterworth"}));
  EXPECT_EQ(m[0].baseline, BaselineKind::kKalman);
  EXPECT_FALSE(NeedsModel(m));
  EXPECT_TRUE(NeedsModel(ParseStudyMethods("gaussian,regression", "m")));
}

TEST(StudyMethods, BadListsAreOneErrorLine) {
  EXPECT_EQ(testing::ErrorOf([] { ParseStudyMethods("regression,median", "--methods"); }).rfind(
                "--methods: unknown method 'median' (", 0),
            0u);
  EXPECT_EQ(testing::ErrorOf([] { ParseStudyMethods("regression,5", "--methods"); }),
            "--methods: budget '5' follows no optimize or finetune-clip method");
  EXPECT_EQ(testing::ErrorOf([] { ParseStudyMethods("optimize:x", "--methods"); }),
            "--methods: iteration budget must be a whole number, got 'x'");
  EXPECT_EQ(testing::ErrorOf([] { ParseStudyMethods("savgol:3", "--methods"); }),
            "--methods: method 'savgol' takes no ':' budget");
}

}  // namespace
}  // namespace mdvae
