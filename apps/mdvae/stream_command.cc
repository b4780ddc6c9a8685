// mdvae stream: live denoising (runtime/streaming_denoiser.h). Frames arrive as text lines on
// stdin and leave, denoised, on stdout, L frames later (L = --stream_lookahead), each line
// flushed as soon as it is known. Given .npz observation files instead, it replays each one
// frame by frame through the same denoiser and writes what a live run would have produced, as
// a result file that `mdvae evaluate` scores (how docs/denoising.md's streaming table is made).
//
// Input lines: 66 numbers (x y z of the 22 body joints, metres, world frame; separated by
// spaces, tabs or commas), `nan` for a joint not seen; an empty line is a dropped frame; lines
// starting with '#' are skipped. Output lines: the frame's index, then its 66 numbers.
#include <gflags/gflags.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "command.h"
#include "common/blas_threads.h"
#include "common/error.h"
#include "common_flags.h"
#include "config/inference_options.h"
#include "npz_inputs.h"
#include "runtime/observation_arrays.h"
#include "runtime/result_arrays.h"
#include "runtime/runtime_model.h"
#include "runtime/streaming_denoiser.h"

DEFINE_int32(stream_lookahead, 3, "stream: frames of look-ahead L (frame t leaves once frame t+L has arrived)");
DEFINE_int32(stream_hop, 1, "stream: frames denoised per segment (cost per frame ~ 1/hop, latency + hop - 1)");
DEFINE_int32(stream_context, 21, "stream: frames at 30 Hz each segment spans (0: the model's window)");
DEFINE_double(stream_fps, 30.0, "stream: the frame rate of the lines on stdin");
DEFINE_bool(stream_half_precision, true,
            "stream: the networks' per-step products on half-precision weights (a third less per frame; "
            "false: float32, as offline)");
DEFINE_bool(stream_local_linear, false,
            "stream: the fusion fits a line, not a constant, to the residuals near each frame");

namespace mdvae::app {
namespace {

constexpr int kJoints = 22;
constexpr size_t kMaxLine = 16384;  // 66 numbers need ~1.5 kB; a longer line is not a frame

StreamingDenoiserOptions OptionsFromFlags(const RuntimeModel& model, double fps) {
  StreamingDenoiserOptions o;
  o.lookahead = FLAGS_stream_lookahead;
  o.hop = FLAGS_stream_hop;
  o.context = FLAGS_stream_context;
  o.fps = fps;
  o.local_linear_fusion = FLAGS_stream_local_linear;
  o.half_precision_weights = FLAGS_stream_half_precision;
  o.inference = WithInferenceOverrides(InferenceOptionsOf(model.config), app::InferenceOverridesFromFlags());
  if (FLAGS_stream_lookahead < 0) throw MakeError("--stream_lookahead", "must be >= 0, got ", FLAGS_stream_lookahead);
  if (FLAGS_stream_hop < 1) throw MakeError("--stream_hop", "must be >= 1, got ", FLAGS_stream_hop);
  return o;
}

void PrintFrames(const std::vector<StreamedFrame>& frames) {
  for (const StreamedFrame& f : frames) {
    std::printf("%lld", static_cast<long long>(f.index));
    for (double v : f.joints) std::printf(std::isfinite(v) ? " %.6f" : " nan", v);
    std::printf("\n");
  }
  if (!frames.empty()) std::fflush(stdout);
}

// One input line -> 66 values; false for a dropped frame (empty line). Throws
// "stdin:LINE: ..." for anything else that is not 66 numbers.
bool ParseFrameLine(const std::string& line, int64_t number, std::vector<double>* joints) {
  joints->clear();
  const char* p = line.c_str();
  while (*p) {
    while (*p == ' ' || *p == '\t' || *p == ',' || *p == '\r') ++p;
    if (!*p) break;
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p) {
      throw MakeError("stdin:" + std::to_string(number), "not a number at column ", p - line.c_str() + 1);
    }
    if (std::isinf(v) || (std::isfinite(v) && std::abs(v) > 1000.0)) {
      throw MakeError("stdin:" + std::to_string(number), "coordinate ", v, " m is beyond 1 km");
    }
    joints->push_back(v);
    p = end;
  }
  if (joints->empty()) return false;
  if (joints->size() != kJoints * 3) {
    throw MakeError("stdin:" + std::to_string(number), "expected 66 numbers (22 joints x 3), got ", joints->size());
  }
  return true;
}

int StreamStdin(const RuntimeModel& model, const BodyArrays& body) {
  if (!std::isfinite(FLAGS_stream_fps) || FLAGS_stream_fps <= 0) {
    throw MakeError("--stream_fps", "must be > 0, got ", FLAGS_stream_fps);
  }
  StreamingDenoiser stream(model, body, OptionsFromFlags(model, FLAGS_stream_fps));
  std::vector<char> buffer(kMaxLine + 1);
  std::vector<double> joints;
  for (int64_t number = 1;; ++number) {
    std::cin.getline(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    if (std::cin.fail() && !std::cin.eof()) {
      throw MakeError("stdin:" + std::to_string(number), "line longer than ", kMaxLine, " characters");
    }
    const std::string line(buffer.data());
    if (std::cin.eof() && line.empty()) break;
    if (!line.empty() && line[0] == '#') continue;
    PrintFrames(ParseFrameLine(line, number, &joints) ? stream.Push(joints.data()) : stream.PushDropped());
    if (std::cin.eof()) break;
  }
  PrintFrames(stream.Finish());
  return 0;
}

// What a live run gives for one observation file, with the wall time of every push.
ResultArrays Replay(const RuntimeModel& model, const BodyArrays& body, const ObservationArrays& obs,
                    double* max_push_s) {
  StreamingDenoiser stream(model, body, OptionsFromFlags(model, obs.fps));
  ResultArrays r;
  r.frames = obs.frames;
  r.fps = obs.fps;
  r.joints.assign(static_cast<size_t>(obs.frames * kJoints * 3), NAN);
  r.decoded_joints = r.joints;
  r.noise_variance.assign(static_cast<size_t>(obs.frames * kJoints), NAN);
  r.mask = obs.mask;
  const auto keep = [&](const std::vector<StreamedFrame>& frames) {
    for (const StreamedFrame& f : frames) {
      std::copy(f.joints.begin(), f.joints.end(), r.joints.begin() + f.index * kJoints * 3);
      std::copy(f.decoded_joints.begin(), f.decoded_joints.end(), r.decoded_joints.begin() + f.index * kJoints * 3);
      std::copy(f.noise_variance.begin(), f.noise_variance.end(), r.noise_variance.begin() + f.index * kJoints);
    }
  };
  const auto start = std::chrono::steady_clock::now();
  for (int64_t t = 0; t < obs.frames; ++t) {
    const auto t0 = std::chrono::steady_clock::now();
    keep(stream.Push(obs.joints.data() + t * kJoints * 3, obs.mask.data() + t * kJoints));
    *max_push_s = std::max(*max_push_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  keep(stream.Finish());
  r.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace

MDVAE_COMMAND(stream, "stream", "--model DIR < FRAMES.txt | --model DIR IN.npz... -o OUT",
              "Live denoising: frames on stdin, denoised frames on stdout L frames later (or replay .npz files)") {
  if (FLAGS_model.empty()) throw Error("--model", "a fine-tuned denoiser folder is required");
  // One window per frame: its matrices are too small for threads to pay, and OpenBLAS's
  // spinning threads beside another job cost 0.5 s per frame here (--threads 0 elsewhere means
  // one thread per core).
  if (FLAGS_threads == 0) SetBlasThreads(1);
  const RuntimeModel model = LoadRuntimeModel(FLAGS_model);
  const BodyArrays body = ReadBodyArrays(BodyPathFromFlags());
  if (args.empty()) return StreamStdin(model, body);

  const std::string out = RequireOutputFlag("stream");
  const NpzInputs inputs = CollectNpzInputs(args, "stream");
  // Everything is computed before anything is written: a bad input leaves no output.
  std::vector<std::pair<std::string, ResultArrays>> results;
  double seconds = 0, max_push_s = 0;
  int64_t frames = 0;
  for (const std::string& in : inputs.files) {
    ResultArrays r = Replay(model, body, ReadObservationArrays(in), &max_push_s);
    seconds += r.runtime_s;
    frames += r.frames;
    results.emplace_back(inputs.OutputFor(in, out), std::move(r));
  }
  if (inputs.to_folder) CreateOutputFolder(out);
  for (const auto& [path, r] : results) WriteResultArrays(path, r);
  std::cout << "stream: " << results.size() << " file(s), " << frames << " frames, look-ahead "
            << FLAGS_stream_lookahead << ", hop " << FLAGS_stream_hop << ": " << 1e3 * seconds / std::max<int64_t>(1, frames)
            << " ms per frame (slowest push " << 1e3 * max_push_s << " ms) -> " << out << "\n";
  return 0;
}

}  // namespace mdvae::app
