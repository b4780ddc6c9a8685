// Loading ground truth / predictions / noisy inputs and scoring them as `mdvae evaluate` does.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <filesystem>

#include "common/atomic_file.h"
#include "eval/eval_case.h"
#include "eval/eval_report.h"
#include "eval/noise_protocols.h"
#include "eval_test_helpers.h"
#include "io_torch/npy_tensor.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::ErrorOf;

struct Fixture {
  BodyModel body = testing::EvalBody();
  BodyProvider provider = [this]() -> const BodyModel& { return body; };
  std::string dir = testing::TempDir();
};

const MotionMetrics& Row(const std::vector<ReportRow>& rows, const std::string& label) {
  for (const ReportRow& r : rows) {
    if (r.label == label) return r.metrics;
  }
  ADD_FAILURE() << "no row " << label;
  return rows.front().metrics;
}

TEST(EvalCase, ScoresExportedFusedDecodedAndNoisyRowsOfAnObservation) {
  Fixture f;
  const MotionSequence seq = testing::WavySequence(50, 30.0);
  const NoisyObservation obs = CorruptSequence(seq, f.body, NoiseProtocol::kPoseParams, {}, 1);
  const std::string gt_path = f.dir + "/take.obs.npz", pred_path = f.dir + "/take.npz";
  WriteNpz(gt_path, ObservationNpz(obs));
  // A denoise output: the clean parameters exported, fused joints 1 cm off in x, the decoded
  // parameters 2 cm off in y, the decoder's joint slots 3 cm off in z.
  Npz pred;
  pred.Set("joints", obs.gt_joints + torch::tensor({0.01, 0.0, 0.0}, torch::kFloat64));
  pred.Set("poses", obs.gt.poses);
  pred.Set("trans", obs.gt.trans);
  pred.Set("betas", obs.gt.betas);
  pred.Set("decoded_poses", obs.gt.poses);
  pred.Set("decoded_trans", obs.gt.trans + torch::tensor({0.0, 0.02, 0.0}, torch::kFloat64));
  pred.Set("decoded_joints", (obs.gt_joints + torch::tensor({0.0, 0.0, 0.03}, torch::kFloat64)).to(torch::kFloat32));
  pred.Set("runtime_s", torch::tensor(2.5, torch::kFloat64));
  WriteNpz(pred_path, pred);

  const EvalCase c = LoadEvalCase(gt_path, pred_path, "", f.provider);
  ASSERT_EQ(c.rows.size(), 5u);
  EXPECT_EQ(c.rows[0].first, "exported motion");
  EXPECT_EQ(c.rows[1].first, "fused joints");
  EXPECT_EQ(c.rows[2].first, "decoded params");
  EXPECT_EQ(c.rows[3].first, "decoded joints");
  EXPECT_EQ(c.rows[4].first, "noisy input");
  const std::vector<ReportRow> rows = ScoreEvalCase(c, f.provider, {});
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows[0].label, "ground truth");
  EXPECT_EQ(rows[1].label, "exported motion");
  EXPECT_EQ(rows[6].label, "exported vs fused joints");
  EXPECT_NEAR(Row(rows, "decoded joints").mpjpe_mm, 30.0, 1e-4);  // float32 storage
  EXPECT_NEAR(Row(rows, "decoded joints").accel_error_m_s2, 0.0, 1e-3);
  EXPECT_TRUE(std::isnan(Row(rows, "decoded joints").v2v_mm));
  EXPECT_NEAR(Row(rows, "noisy input").mpjpe_mm, 129.0, 0.02 * 129.0);
  EXPECT_GT(Row(rows, "noisy input").v2v_mm, 0.0);  // pose-params observations carry parameters
  EXPECT_NEAR(Row(rows, "fused joints").mpjpe_mm, 10.0, 1e-9);
  EXPECT_NEAR(Row(rows, "fused joints").accel_error_m_s2, 0.0, 1e-9);
  EXPECT_TRUE(std::isnan(Row(rows, "fused joints").v2v_mm));
  EXPECT_NEAR(Row(rows, "fused joints").runtime_ms_per_frame, 50.0, 1e-9);
  EXPECT_NEAR(Row(rows, "exported motion").mpjpe_mm, 0.0, 1e-9);
  EXPECT_NEAR(Row(rows, "exported motion").v2v_mm, 0.0, 1e-9);
  EXPECT_NEAR(Row(rows, "decoded params").mpjpe_mm, 20.0, 1e-9);
  EXPECT_NEAR(Row(rows, "decoded params").v2v_mm, 20.0, 1e-9);
  EXPECT_TRUE(std::isnan(Row(rows, "noisy input").runtime_ms_per_frame));
  EXPECT_NEAR(Row(rows, "ground truth").accel_m_s2, Row(rows, "exported motion").accel_m_s2, 1e-9);
  // The difference of what is written and what is reported: 1 cm, moving together.
  EXPECT_NEAR(Row(rows, "exported vs fused joints").mpjpe_mm, 10.0, 1e-9);
  EXPECT_NEAR(Row(rows, "exported vs fused joints").accel_error_m_s2, 0.0, 1e-9);
  EXPECT_TRUE(std::isnan(Row(rows, "exported vs fused joints").skate_m_s));
  EXPECT_TRUE(std::isnan(Row(rows, "exported vs fused joints").v2v_mm));
}

TEST(EvalCase, PredictionsAreAlsoScoredOnTheEntriesTheNoisyInputObserved) {
  Fixture f;
  const MotionSequence seq = testing::WavySequence(40, 30.0);
  const NoisyObservation obs = CorruptSequence(seq, f.body, NoiseProtocol::kJointsGaussian, {}, 2);
  Npz observation = ObservationNpz(obs);
  torch::Tensor mask = torch::ones({40, 22}, torch::kFloat32);
  mask.narrow(0, 10, 5).fill_(0.0);  // 5 frames dropped: 5 * 22 of 880 entries
  mask.index_put_({20, 3}, 0.0);     // and one joint of one frame
  observation.Set("mask", mask);
  const std::string gt_path = f.dir + "/masked.obs.npz", pred_path = f.dir + "/masked.npz";
  WriteNpz(gt_path, observation);
  // 1 cm off where observed, 1 m off where the input had nothing.
  const torch::Tensor offset = torch::where(mask.to(torch::kBool).unsqueeze(-1),
                                            torch::tensor({0.01, 0.0, 0.0}, torch::kFloat64),
                                            torch::tensor({1.0, 0.0, 0.0}, torch::kFloat64));
  Npz pred;
  pred.Set("joints", obs.gt_joints + offset);
  WriteNpz(pred_path, pred);

  const EvalCase c = LoadEvalCase(gt_path, pred_path, "", f.provider);
  ASSERT_EQ(c.rows.size(), 3u);
  EXPECT_EQ(c.rows[2].first, std::string("fused joints") + kObservedEntriesSuffix);
  const std::vector<ReportRow> rows = ScoreEvalCase(c, f.provider, {});
  const double dropped = 5 * 22 + 1, all = 40 * 22;
  EXPECT_NEAR(Row(rows, "fused joints").mpjpe_mm, (10.0 * (all - dropped) + 1000.0 * dropped) / all, 1e-9);
  EXPECT_NEAR(Row(rows, "fused joints (observed entries)").mpjpe_mm, 10.0, 1e-9);
  EXPECT_NEAR(Row(rows, "fused joints (observed entries)").accel_error_m_s2, 0.0, 1e-9);
  EXPECT_TRUE(std::isnan(Row(rows, "noisy input").v2v_mm));
}

TEST(EvalCase, AmassGroundTruthIsPosedThroughTheBody) {
  Fixture f;
  const MotionSequence seq = testing::WavySequence(20, 30.0);
  const std::string gt_path = f.dir + "/clean.npz", pred_path = f.dir + "/pred.npz";
  WriteAmass(gt_path, seq);
  Npz pred;
  pred.Set("joints", PosedJoints(ParamsFromSequence(seq), f.body));
  WriteNpz(pred_path, pred);
  const std::vector<ReportRow> rows = ScoreEvalCase(LoadEvalCase(gt_path, pred_path, "", f.provider), f.provider, {});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_NEAR(Row(rows, "fused joints").mpjpe_mm, 0.0, 1e-6);
}

TEST(EvalCase, MismatchesAreOneClearLine) {
  Fixture f;
  const std::string gt_path = f.dir + "/gt.npz", pred_path = f.dir + "/p.npz", bad_path = f.dir + "/b.npz";
  Npz gt, pred, bad;
  gt.Set("joints", torch::zeros({10, 22, 3}, torch::kFloat64));
  pred.Set("joints", torch::zeros({12, 22, 3}, torch::kFloat64));
  bad.Set("joints", torch::zeros({10, 17, 3}, torch::kFloat64));
  WriteNpz(gt_path, gt);
  WriteNpz(pred_path, pred);
  WriteNpz(bad_path, bad);
  EXPECT_EQ(ErrorOf([&] { LoadEvalCase(gt_path, pred_path, "", f.provider); }),
            pred_path + ": 'joints' has 12 frames but the ground truth " + gt_path + " has 10");
  EXPECT_EQ(ErrorOf([&] { LoadEvalCase(gt_path, bad_path, "", f.provider); }),
            bad_path + ": 'joints' has shape [10,17,3], expected [N,22,3] (or more joints in SMPL order)");
  Npz empty;
  empty.Set("x", torch::zeros({1}));
  WriteNpz(bad_path, empty);
  EXPECT_EQ(ErrorOf([&] { LoadEvalCase(gt_path, bad_path, "", f.provider); }),
            bad_path + ": no prediction (expected 'joints', 'decoded_joints' or poses/trans)");
  // Decoded joints alone are a prediction of their own row.
  Npz decoded_only;
  decoded_only.Set("decoded_joints", torch::zeros({10, 22, 3}, torch::kFloat64));
  WriteNpz(bad_path, decoded_only);
  const EvalCase c = LoadEvalCase(gt_path, bad_path, "", f.provider);
  ASSERT_EQ(c.rows.size(), 1u);  // a plain-joints ground truth has no noisy input
  EXPECT_EQ(c.rows[0].first, "decoded joints");
}

TEST(EvalCase, FolderFilesAreMatchedByName) {
  Fixture f;
  namespace fs = std::filesystem;
  fs::create_directories(f.dir + "/gt");
  fs::create_directories(f.dir + "/pred");
  WriteFileAtomically(f.dir + "/gt/a.npz", "x");
  WriteFileAtomically(f.dir + "/pred/a.npz", "x");
  WriteFileAtomically(f.dir + "/pred/notes.txt", "x");
  const std::vector<EvalFiles> files = MatchEvalFiles(f.dir + "/gt", f.dir + "/pred", "");
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0].name, "a.npz");
  WriteFileAtomically(f.dir + "/pred/b.npz", "x");
  EXPECT_EQ(ErrorOf([&] { MatchEvalFiles(f.dir + "/gt", f.dir + "/pred", ""); }),
            f.dir + "/gt: no ground truth 'b.npz' for " + f.dir + "/pred/b.npz (files are matched by name)");
}

TEST(EvalReport, MeanRowsSkipNotApplicableAndFilesAreWrittenTogether) {
  MotionMetrics a{10, 1.0, 2.0, std::nan(""), 1, 2, 3, 0.1, std::nan("")};
  MotionMetrics b{20, 3.0, 4.0, 6.0, 1, 2, 3, 0.3, std::nan("")};
  const std::vector<ReportRow> rows = {{"x.npz", "fused joints", a}, {"y.npz", "fused joints", b}};
  const std::vector<ReportRow> mean = MeanRows(rows);
  ASSERT_EQ(mean.size(), 1u);
  EXPECT_EQ(mean[0].file, "mean");
  EXPECT_EQ(mean[0].metrics.frames, 30);
  EXPECT_DOUBLE_EQ(mean[0].metrics.mpjpe_mm, 2.0);
  EXPECT_DOUBLE_EQ(mean[0].metrics.v2v_mm, 6.0);
  EXPECT_TRUE(std::isnan(mean[0].metrics.runtime_ms_per_frame));
  const std::string md = FormatMarkdownReport(mean);
  EXPECT_NE(md.find("| mean | fused joints | 30 | 2.0 | 3.0 | 6.0 | 1.00 | 2.00 | 3.00 | 0.200 | n/a |"),
            std::string::npos)
      << md;
  const std::string csv = FormatCsvReport(rows);
  EXPECT_NE(csv.find("x.npz,fused joints,10,1,2,,1,2,3,0.1,\n"), std::string::npos) << csv;
  const std::string base = testing::TempDir() + "/report";
  WriteReportFiles(base + ".md", rows);
  EXPECT_EQ(ReadFileToString(base + ".csv"), csv);
  EXPECT_EQ(ReadFileToString(base + ".md"), FormatMarkdownReport(rows));
}

}  // namespace
}  // namespace mdvae
