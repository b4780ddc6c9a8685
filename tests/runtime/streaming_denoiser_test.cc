// StreamingDenoiser (runtime/streaming_denoiser.h) on the shipped model and the committed 4 cm
// sample: a segment that holds the whole clip gives the offline result exactly; frames leave
// exactly L pushes late (in groups of `hop`); dropped frames and missing joints still give
// finite frames that beat the noisy input; bad settings are refused with one line; and the
// text protocol of `mdvae stream` (stdin -> stdout), its replay of .npz files and its errors.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "apps/cli_runner.h"
#include "common/blas_threads.h"
#include "common/error.h"
#include "io/npz.h"
#include "nn/half_gemv.h"
#include "runtime/observation_arrays.h"
#include "runtime/runtime_denoise.h"
#include "runtime/streaming_denoiser.h"
#include "test_support.h"

namespace mdvae {
namespace {

const std::string kSample = "data/samples/dataset-1_bye_active_001_joints-gaussian.npz";

struct Shipped {
  RuntimeModel model = LoadRuntimeModel(std::string(MDVAE_SOURCE_DIR) + "/data/models/default");
  BodyArrays body = ReadBodyArrays(std::string(MDVAE_SOURCE_DIR) + "/data/body/neutral.npz");
  ObservationArrays sample = ReadObservationArrays(std::string(MDVAE_SOURCE_DIR) + "/" + kSample);
  std::vector<double> truth;  // gt_joints [N*66]
  Shipped() {
    // One window per push: OpenBLAS's threads beside a busy core made each push ~1 s.
    SetBlasThreads(1);
    const Npz npz = ReadNpz(std::string(MDVAE_SOURCE_DIR) + "/" + kSample);
    truth = npz.Get("gt_joints").ToDoubles("gt_joints");
  }
};
const Shipped& S() {
  static const Shipped* s = new Shipped();
  return *s;
}

ObservationArrays FirstFrames(const ObservationArrays& obs, int64_t n) {
  ObservationArrays o = obs;
  o.frames = n;
  o.joints.resize(static_cast<size_t>(n * 66));
  o.mask.resize(static_cast<size_t>(n * 22));
  return o;
}

// Mean joint error (mm) of frames [first, n) of a [n*66] array against the truth.
double Mpjpe(const std::vector<double>& joints, int64_t first, int64_t n) {
  double sum = 0;
  for (int64_t i = first * 22; i < n * 22; ++i) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) d2 += std::pow(joints[3 * i + a] - S().truth[3 * i + a], 2);
    sum += std::sqrt(d2);
  }
  return 1e3 * sum / static_cast<double>((n - first) * 22);
}

std::vector<StreamedFrame> StreamAll(StreamingDenoiser* s, const ObservationArrays& obs) {
  std::vector<StreamedFrame> out;
  for (int64_t t = 0; t < obs.frames; ++t) {
    for (auto& f : s->Push(obs.joints.data() + 66 * t, obs.mask.data() + 22 * t)) out.push_back(std::move(f));
  }
  for (auto& f : s->Finish()) out.push_back(std::move(f));
  return out;
}

TEST(StreamingDenoiser, ASegmentHoldingTheWholeClipIsTheOfflineResult) {
  const ObservationArrays clip = FirstFrames(S().sample, 31);
  RuntimeDenoiseOptions offline;
  offline.stride = S().model.prior.window;
  offline.export_fit.enabled = false;
  const ResultArrays want = RuntimeDenoise(S().model, S().body, clip, "clip", offline);

  StreamingDenoiserOptions o;
  o.lookahead = 30;  // the first frame leaves when the 31st arrives: one segment, the whole clip
  o.context = 31;
  o.betas = {0.5, -0.3};  // given, so both runs read the same shape
  o.half_precision_weights = false;  // the offline run's float32 weights
  ObservationArrays with_betas = clip;
  with_betas.betas = o.betas;
  const ResultArrays want_b = RuntimeDenoise(S().model, S().body, with_betas, "clip", offline);
  StreamingDenoiser s(S().model, S().body, o);
  const std::vector<StreamedFrame> got = StreamAll(&s, clip);
  ASSERT_EQ(got.size(), 31u);
  double worst = 0;
  for (const StreamedFrame& f : got) {
    for (int k = 0; k < 66; ++k) {
      worst = std::max(worst, std::abs(f.joints[k] - want_b.joints[f.index * 66 + k]));
      worst = std::max(worst, std::abs(f.decoded_joints[k] - want_b.decoded_joints[f.index * 66 + k]));
    }
    for (int j = 0; j < 22; ++j) worst = std::max(worst, std::abs(f.noise_variance[j] - want_b.noise_variance[f.index * 22 + j]));
  }
  EXPECT_LT(worst, 1e-12);
  // The betas matter: the run with the clip's fitted shape differs (the test is not vacuous).
  double shape_diff = 0;
  for (size_t k = 0; k < want.joints.size(); ++k) shape_diff = std::max(shape_diff, std::abs(want.joints[k] - want_b.joints[k]));
  EXPECT_GT(shape_diff, 1e-6);
  // A line in the fusion instead: the same decoded motion and noise, other fused joints.
  o.local_linear_fusion = true;
  StreamingDenoiser linear(S().model, S().body, o);
  const std::vector<StreamedFrame> lin = StreamAll(&linear, clip);
  ASSERT_EQ(lin.size(), 31u);
  double decoded_diff = 0, fused_diff = 0;
  for (const StreamedFrame& f : lin) {
    for (int k = 0; k < 66; ++k) {
      decoded_diff = std::max(decoded_diff, std::abs(f.decoded_joints[k] - want_b.decoded_joints[f.index * 66 + k]));
      fused_diff = std::max(fused_diff, std::abs(f.joints[k] - want_b.joints[f.index * 66 + k]));
    }
  }
  EXPECT_LT(decoded_diff, 1e-12);
  EXPECT_GT(fused_diff, 1e-6);
}

TEST(StreamingDenoiser, FramesLeaveLookaheadPushesLateInGroupsOfHop) {
  for (const auto& [lookahead, hop] : std::vector<std::pair<int, int>>{{0, 1}, {3, 1}, {10, 1}, {3, 4}}) {
    SCOPED_TRACE("L " + std::to_string(lookahead) + " hop " + std::to_string(hop));
    StreamingDenoiserOptions o;
    o.lookahead = lookahead;
    o.hop = hop;
    StreamingDenoiser s(S().model, S().body, o);
    int64_t next = 0;
    const ObservationArrays& obs = S().sample;
    for (int64_t t = 0; t < 60; ++t) {
      const auto out = s.Push(obs.joints.data() + 66 * t, obs.mask.data() + 22 * t);
      const int64_t due = t - lookahead - next + 1;  // frames <= t - L not yet returned
      if (due >= hop) {
        ASSERT_EQ(static_cast<int64_t>(out.size()), due);
        for (const auto& f : out) EXPECT_EQ(f.index, next++);
      } else {
        EXPECT_TRUE(out.empty()) << "push " << t;
      }
    }
    const auto rest = s.Finish();
    ASSERT_EQ(static_cast<int64_t>(rest.size()), 60 - next);
    for (const auto& f : rest) EXPECT_EQ(f.index, next++);
    EXPECT_EQ(s.frames_pushed(), 0);  // Finish starts the stream again
  }
}

TEST(StreamingDenoiser, BeatsTheNoisyInputAndSurvivesDroppedFramesAndMissingJoints) {
  const ObservationArrays& obs = S().sample;
  const int64_t n = obs.frames;
  std::vector<double> noisy(obs.joints);
  StreamingDenoiserOptions o;
  o.lookahead = 3;
  StreamingDenoiser s(S().model, S().body, o);
  std::vector<double> out(static_cast<size_t>(n * 66), NAN);
  const auto keep = [&](const std::vector<StreamedFrame>& frames) {
    for (const auto& f : frames) std::copy(f.joints.begin(), f.joints.end(), out.begin() + 66 * f.index);
  };
  for (int64_t t = 0; t < n; ++t) {
    if (t >= 80 && t < 85) {
      keep(s.PushDropped());  // five frames never arrived
      continue;
    }
    std::vector<double> frame(obs.joints.begin() + 66 * t, obs.joints.begin() + 66 * (t + 1));
    if (t % 7 == 0) std::fill_n(frame.begin() + 3 * 20, 3, NAN);  // a wrist now and then
    keep(s.Push(frame.data(), obs.mask.data() + 22 * t));
  }
  keep(s.Finish());
  for (double v : out) ASSERT_TRUE(std::isfinite(v));
  const double streamed = Mpjpe(out, 0, n), input = Mpjpe(noisy, 0, n);
  std::cout << "[ stream   ] L 3: " << streamed << " mm against the noisy input's " << input << " mm\n";
  EXPECT_LT(streamed, 0.75 * input);
  // The dropped frames are filled from their neighbours, not left at the origin.
  EXPECT_LT(Mpjpe(std::vector<double>(out), 80, 85), input);
}

// Half-precision weights move the streamed joints by a small fraction of their error, and the
// caller's model is left on float32 weights.
TEST(StreamingDenoiser, HalfPrecisionWeightsChangeTheFramesLittle) {
  const ObservationArrays obs = FirstFrames(S().sample, 90);
  StreamingDenoiserOptions o;
  o.lookahead = 3;
  o.half_precision_weights = false;
  StreamingDenoiser full(S().model, S().body, o);
  o.half_precision_weights = true;
  StreamingDenoiser half(S().model, S().body, o);
  if (!HalfGemvIsVectorised()) GTEST_SKIP() << "no vector half-precision kernel here: float32 runs";
  const std::vector<StreamedFrame> a = StreamAll(&full, obs), b = StreamAll(&half, obs);
  ASSERT_EQ(a.size(), b.size());
  double worst = 0;
  std::vector<double> ja, jb;
  for (size_t k = 0; k < a.size(); ++k) {
    ja.insert(ja.end(), a[k].joints.begin(), a[k].joints.end());
    jb.insert(jb.end(), b[k].joints.begin(), b[k].joints.end());
    for (size_t i = 0; i < a[k].joints.size(); ++i) worst = std::max(worst, std::abs(a[k].joints[i] - b[k].joints[i]));
  }
  std::cout << "[ stream   ] half-precision weights: largest change " << 1e3 * worst << " mm, MPJPE "
            << Mpjpe(ja, 0, 90) << " -> " << Mpjpe(jb, 0, 90) << " mm\n";
  EXPECT_GT(worst, 0.0);     // the half copy is what ran
  EXPECT_LT(worst, 2e-3);    // metres
  EXPECT_LT(std::abs(Mpjpe(ja, 0, 90) - Mpjpe(jb, 0, 90)), 0.2);
  o.half_precision_weights = false;
  StreamingDenoiser again(S().model, S().body, o);
  const std::vector<StreamedFrame> c = StreamAll(&again, obs);
  EXPECT_EQ(c[40].joints, StreamAll(&full, obs)[40].joints);  // the shared model is unchanged
}

TEST(StreamingDenoiser, RefusesSettingsThatCannotWork) {
  const auto refuse = [](StreamingDenoiserOptions o, const std::string& part) {
    try {
      StreamingDenoiser s(S().model, S().body, o);
      ADD_FAILURE() << "accepted: " << part;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  };
  StreamingDenoiserOptions o;
  o.lookahead = 30;
  o.hop = 2;
  refuse(o, "look-ahead 30 + hop 2 frames must fit the segment of 21 input frames (context 21 at 30 Hz)");
  o.context = 0;  // the model's window
  refuse(o, "look-ahead 30 + hop 2 frames must fit the segment of 31 input frames");
  o = {};
  o.lookahead = -1;
  refuse(o, "look-ahead must be >= 0");
  o = {};
  o.fps = 0;
  refuse(o, "frame rate must be > 0");
  o = {};
  o.betas.assign(1000, 0.0);
  refuse(o, "1000 betas given");
  // At 120 Hz a segment spans four times the input frames: L = 30 then fits.
  o = {};
  o.fps = 120;
  o.lookahead = 30;
  StreamingDenoiser s(S().model, S().body, o);
  EXPECT_EQ(s.segment_frames(), 81);  // 21 frames at 30 Hz: (21 - 1) * 4 + 1
}

}  // namespace

namespace testing {
namespace {

std::string Stream() { return "\"$MDVAE\" stream --model data/models/default "; }

// The sample's first frames as text lines, frame 3 dropped (an empty line).
std::string SampleLines(int64_t n) {
  const ObservationArrays& obs = S().sample;
  std::ostringstream text;
  text << "# x y z of 22 joints per line\n";
  for (int64_t t = 0; t < n; ++t) {
    if (t == 3) {
      text << "\n";
      continue;
    }
    for (int k = 0; k < 66; ++k) text << (k ? " " : "") << obs.joints[66 * t + k];
    text << "\n";
  }
  return text.str();
}

TEST(StreamCli, TextFramesInDenoisedFramesOutInOrder) {
  const std::string dir = TempDir();
  WriteText(dir + "/frames.txt", SampleLines(40));
  const CliResult r = RunShell(Stream() + "--stream_lookahead 3 < '" + dir + "/frames.txt'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  int64_t expect = 0;
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    int64_t index;
    fields >> index;
    EXPECT_EQ(index, expect++);
    int count = 0;
    double v;
    while (fields >> v) {
      EXPECT_TRUE(std::isfinite(v)) << line;
      ++count;
    }
    EXPECT_EQ(count, 66) << line;
  }
  EXPECT_EQ(expect, 40);  // every frame, the dropped one included
}

TEST(StreamCli, ReplaysObservationFilesForEvaluate) {
  const std::string dir = TempDir();
  const CliResult r = RunShell(Stream() + "--stream_lookahead 3 " + kSample + " -o '" + dir + "/out.npz'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("stream: 1 file(s), 185 frames, look-ahead 3, hop 1"), std::string::npos) << r.out;
  const Npz npz = ReadNpz(dir + "/out.npz");
  const std::vector<double> joints = npz.Get("joints").ToDoubles("joints");
  ASSERT_EQ(joints.size(), 185u * 66u);
  EXPECT_LT(Mpjpe(joints, 0, 185), 0.75 * Mpjpe(S().sample.joints, 0, 185));
  const CliResult eval = RunShell("\"$MDVAE\" evaluate --gt " + kSample + " --pred '" + dir + "/out.npz' -o '" + dir +
                                  "/report'");
  EXPECT_EQ(eval.exit_code, 0) << eval.err;
}

TEST(StreamCli, BadLinesAndFlagsAreOneLine) {
  const std::string dir = TempDir();
  WriteText(dir + "/short.txt", SampleLines(2) + "1 2 3\n");
  ExpectOneErrorLine(RunShell(Stream() + "< '" + dir + "/short.txt'"), {"stdin:4", "expected 66 numbers", "got 3"});
  WriteText(dir + "/word.txt", "1 2 x\n");
  ExpectOneErrorLine(RunShell(Stream() + "< '" + dir + "/word.txt'"), {"stdin:1", "not a number at column 5"});
  std::string far = "5000";
  for (int k = 0; k < 65; ++k) far += " 0";
  WriteText(dir + "/far.txt", far + "\n");
  ExpectOneErrorLine(RunShell(Stream() + "< '" + dir + "/far.txt'"), {"stdin:1", "beyond 1 km"});
  ExpectOneErrorLine(RunShell(Stream() + "--stream_hop 0 < /dev/null"), {"--stream_hop", "must be >= 1"});
  ExpectOneErrorLine(RunShell(Stream() + "--stream_lookahead 40 < /dev/null"), {"look-ahead 40", "raise the context"});
  ExpectOneErrorLine(RunShell("\"$MDVAE\" stream < /dev/null"), {"--model"});
}

}  // namespace
}  // namespace testing
}  // namespace mdvae
