#include "study/study_clips.h"

#include <cmath>
#include <filesystem>

#include "common/error.h"
#include "io_torch/npy_tensor.h"
#include "motion/motion_sequence.h"
#include "motion/resample.h"
#include "prior/motion_dataset.h"
#include "smpl/body_model.h"

namespace mdvae {

uint64_t StudyClipSeed(uint64_t seed, bool tuning_split, NoiseProtocol protocol, int64_t index) {
  const uint64_t s = tuning_split ? 0 : 1;
  uint64_t slot = 0;
  switch (protocol) {
    case NoiseProtocol::kJointsGaussian: slot = 2 * s; break;
    case NoiseProtocol::kEstimator: slot = 2 * s + 1; break;
    case NoiseProtocol::kPoseParams: slot = 4 + s; break;
  }
  return seed + 1000 * slot + static_cast<uint64_t>(index);
}

std::string StudyClipPath(const std::string& study_dir, const std::string& split, NoiseProtocol protocol,
                          const std::string& take) {
  return (std::filesystem::path(study_dir) / "clips" / split / NoiseProtocolName(protocol) / (take + ".npz")).string();
}

std::vector<std::string> SplitTakes(const std::string& dataset_dir, const std::string& split) {
  const std::string manifest = (std::filesystem::path(dataset_dir) / "manifest.csv").string();
  std::vector<std::string> takes;
  for (const ManifestRow& row : ReadManifest(manifest)) {
    if (row.split == split) takes.push_back(row.take);
  }
  if (takes.empty()) throw MakeError(manifest, "no take of split '", split, "'");
  return takes;
}

bool MakeStudyClip(const std::string& dataset_dir, const std::string& take, const BodyModel& body,
                   NoiseProtocol protocol, const NoiseOptions& noise, uint64_t seed, double fps,
                   const std::string& path) {
  if (std::filesystem::exists(path)) return false;
  MotionSequence seq = ReadAmass((std::filesystem::path(dataset_dir) / (take + ".npz")).string());
  if (fps > 0 && std::abs(seq.fps - fps) > 1e-6) seq = ResampleSequence(seq, fps);
  torch::NoGradGuard no_grad;
  const NoisyObservation obs = CorruptSequence(seq, body, protocol, noise, seed);
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  WriteNpz(path, ObservationNpz(obs));
  return true;
}

}  // namespace mdvae
