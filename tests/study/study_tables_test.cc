// The study's cached cells and tuning tables read back as written, and its means and
// summary say what the cells say; the clips' seeds are the noisy corpus script's.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "study/baseline_tuning.h"
#include "study/study_cell.h"
#include "study/study_clips.h"
#include "study/study_report.h"
#include "test_support.h"

namespace mdvae {
namespace {

StudyCell Cell(const std::string& method, const std::string& clip, double mpjpe, double wall) {
  StudyCell c;
  c.protocol = "estimator", c.clip = clip, c.method = method, c.frames = 40, c.threads = 1;
  c.mpjpe_mm = mpjpe, c.wall_ms_per_frame = wall, c.accel_err_m_s2 = mpjpe / 10;
  return c;
}

TEST(StudyTables, CellRowsRoundTripWithNaNAsEmpty) {
  StudyCell c = Cell("savgol", "01_01", 41.234567891234, 0.0123);
  c.params = "window=9 order=2";
  c.v2v_mm = NAN;
  const std::string row = StudyCsvRow(c);
  EXPECT_NE(row.find(",,"), std::string::npos);  // v2v empty
  const StudyCell back = ParseStudyCsvRow(row, "x.csv");
  EXPECT_EQ(StudyCsvRow(back), row);
  EXPECT_EQ(back.params, "window=9 order=2");
  EXPECT_NEAR(back.mpjpe_mm, 41.23456789, 1e-8);
  EXPECT_TRUE(std::isnan(back.v2v_mm));
  EXPECT_EQ(testing::ErrorOf([] { ParseStudyCsvRow("a,b,c", "x.csv"); }).rfind("x.csv: expected ", 0), 0u);

  const std::string dir = testing::TempDir();
  WriteStudyCellFile(dir + "/c.csv", c);
  EXPECT_EQ(StudyCsvRow(ReadStudyCellFile(dir + "/c.csv")), row);
  std::ofstream(dir + "/t.csv") << StudyCsvHeader() << "\n" << row;  // no final newline: cut short
  EXPECT_NE(testing::ErrorOf([&] { ReadStudyCellFile(dir + "/t.csv"); }).find("truncated"), std::string::npos);
}

TEST(StudyTables, MeansSkipUndefinedValuesAndTheSummaryMarksTheFront) {
  std::vector<StudyCell> cells = {Cell("noisy", "a", 60, NAN), Cell("noisy", "b", 70, NAN),
                                  Cell("gaussian", "a", 40, 0.01), Cell("gaussian", "b", 44, 0.03),
                                  Cell("regression", "a", 30, 2.0), Cell("regression", "b", NAN, 4.0),
                                  Cell("optimize:10", "a", 35, 50.0), Cell("optimize:10", "b", 37, 70.0)};
  const std::vector<StudyMean> means = MeanCells(cells);
  ASSERT_EQ(means.size(), 4u);
  EXPECT_EQ(means[1].method, "gaussian");
  EXPECT_DOUBLE_EQ(means[1].mean.mpjpe_mm, 42.0);
  EXPECT_DOUBLE_EQ(means[1].mean.wall_ms_per_frame, 0.02);
  EXPECT_DOUBLE_EQ(means[2].mean.mpjpe_mm, 30.0);  // the NaN clip skipped
  EXPECT_EQ(means[2].clips, 2);
  EXPECT_EQ(means[2].mean.frames, 80);
  // Front of (wall, MPJPE): gaussian (fastest) and regression; optimize:10 is slower and
  // worse than regression; the noisy input has no time.
  EXPECT_EQ(RuntimeParetoFront(means, "estimator"), (std::vector<size_t>{1, 2}));
  const std::string md = FormatStudySummary(means, {{"estimator", "gaussian", "sigma_frames=2", 41.5, 3, true}}, "# S\n");
  EXPECT_NE(md.find("| gaussian |  | 2 | 42.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| optimize:10 |  | 2 | 36.0 |"), std::string::npos);
  EXPECT_NE(md.find("| **sigma_frames=2** | **41.50** | 3 |"), std::string::npos);
  EXPECT_EQ(FormatStudyCsv(cells).substr(0, StudyCsvHeader().size()), StudyCsvHeader());
}

TEST(StudyTables, TuningPicksTheLowestValidationErrorAndReadsBack) {
  // A noisy constant-velocity track: every setting is scored; the winner has the lowest mean.
  torch::manual_seed(3);
  torch::Tensor gt = torch::zeros({60, 22, 3}, kF64);
  for (int t = 0; t < 60; ++t) gt[t] = 0.02 * t;
  const torch::Tensor noisy = gt + 0.03 * torch::randn({60, 22, 3}, kF64);
  const std::vector<TuningClip> clips = {{noisy, torch::ones({60, 22}, torch::kBool), gt, 30.0}};
  BaselineParams best;
  const std::vector<TuningRow> rows = TuneBaseline(BaselineKind::kGaussian, "joints-gaussian", clips, &best);
  ASSERT_EQ(rows.size(), BaselineGrid(BaselineKind::kGaussian, 30.0).size());
  size_t chosen = 0, argmin = 0;
  for (size_t k = 0; k < rows.size(); ++k) {
    if (rows[k].chosen) chosen = k;
    if (rows[k].val_mpjpe_mm < rows[argmin].val_mpjpe_mm) argmin = k;
    EXPECT_EQ(rows[k].clips, 1);
  }
  EXPECT_EQ(chosen, argmin);
  EXPECT_EQ(BaselineParamString(best), rows[argmin].params);
  // On a line with this much noise the widest kernels win over sigma 1.
  EXPECT_GT(best.gaussian.sigma_frames, 1.0);
  const std::vector<TuningRow> back = ParseTuningCsv(FormatTuningCsv(rows), "t.csv");
  EXPECT_EQ(FormatTuningCsv(back), FormatTuningCsv(rows));
  EXPECT_EQ(BaselineParamString(ChosenParams(BaselineKind::kGaussian, 30.0, back, "t.csv")), rows[argmin].params);
  EXPECT_EQ(testing::ErrorOf([] { TuneBaseline(BaselineKind::kKalman, "estimator", {}, nullptr); }),
            "kalman: no validation clip to tune on (estimator)");
}

}  // namespace
}  // namespace mdvae

namespace mdvae {
namespace {

TEST(StudyTables, ClipSeedsAreMakeNoisyCorpusBases) {
  // scripts/make-noisy-corpus.sh: val joints-gaussian 3000, val estimator 4000, test 5000 / 6000,
  // plus the take's index in the split.
  EXPECT_EQ(StudyClipSeed(3000, /*tuning_split=*/true, NoiseProtocol::kJointsGaussian, 0), 3000u);
  EXPECT_EQ(StudyClipSeed(3000, /*tuning_split=*/true, NoiseProtocol::kEstimator, 7), 4007u);
  EXPECT_EQ(StudyClipSeed(3000, /*tuning_split=*/false, NoiseProtocol::kJointsGaussian, 12), 5012u);
  EXPECT_EQ(StudyClipSeed(3000, /*tuning_split=*/false, NoiseProtocol::kEstimator, 0), 6000u);
  // pose-params apart from both.
  EXPECT_EQ(StudyClipSeed(3000, /*tuning_split=*/false, NoiseProtocol::kPoseParams, 0), 8000u);
}

}  // namespace
}  // namespace mdvae
