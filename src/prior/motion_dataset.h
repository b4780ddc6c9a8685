// Training windows of Motion-DVAE from a dataset folder written by
// `mdvae build-dataset`: DATASET_DIR/manifest.csv (columns take, source, frames,
// fps, mean_residual_mm, max_residual_mm, split; extra columns are ignored) and one
// AMASS .npz per take, <take>.npz. Each take of the chosen split becomes states
// (motion/motion_state.h) and is cut into windows of T+1 frames, each canonicalised
// from its own first frame (motion/windows.h). The prepared windows are cached as
// DATASET_DIR/windows_<split>.npz, keyed by a hash of the manifest, the take files'
// sizes, the body model file and the window options, so that re-runs skip the FK.
// Time warping (MotionDatasetOptions::speeds) adds each take again played faster or slower.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

namespace mdvae {

struct ManifestRow {
  std::string take;   // file stem: DATASET_DIR/<take>.npz
  std::string source;
  int64_t frames = 0;
  double fps = 0.0;
  std::string split;  // "train", "val" or "test"
};

// Throws mdvae::Error("<manifest>: ...") if absent, without the required
// columns, or with a malformed row (the message names the line).
std::vector<ManifestRow> ReadManifest(const std::string& manifest_path);

struct MotionDatasetOptions {
  std::string split = "train";
  std::string body_path;          // SMPL-family body model used for the joint slots
  int64_t window = 30;            // T (windows hold T+1 frames)
  int64_t stride = 10;
  int64_t max_windows = 0;        // > 0: keep max_windows evenly spaced ones (after caching)
  bool use_cache = true;          // read / write windows_<split>.npz
  // Playback speeds (time warping): each take enters once per speed, resampled to 30 Hz as if
  // it had been captured at fps * speed, so 1.25 plays it a quarter faster and 0.8 slower.
  // People walk, turn and dance at many tempi; a corpus of a few hours holds few of them.
  // Each must be in [0.5, 2]; {1}: the takes as captured.
  std::vector<double> speeds = {1.0};
};

struct MotionDataset {
  torch::Tensor windows;               // [W, T+1, D] float32, each canonical
  std::vector<std::string> takes;      // takes of the split, manifest order
  std::vector<std::string> take_sources;  // the manifest's source of each take (the imported file)
  std::vector<int64_t> take_index;     // [W] index into takes
  std::vector<int64_t> starts;         // [W] first frame of the window in its take (at its speed)
  std::vector<double> speed;           // [W] the playback speed the window was cut at
  bool from_cache = false;
  int64_t size() const { return windows.defined() ? windows.size(0) : 0; }
};

// Loads (or reads from the cache) the windows of one split. Errors name the file:
// a missing manifest or take, a split with no takes, or a split whose takes are all
// shorter than T+1 frames. Takes not at 30 Hz are resampled (motion/resample.h).
MotionDataset LoadMotionDataset(const std::string& dataset_dir, const MotionDatasetOptions& options);

// The cache file of a split: DATASET_DIR/windows_<split>.npz, or windows_<split>_speeds_0.8_1.npz
// for other speeds than {1} (so that a time-warped run leaves the plain cache in place).
std::string WindowCachePath(const std::string& dataset_dir, const std::string& split,
                            const std::vector<double>& speeds = {1.0});

}  // namespace mdvae
