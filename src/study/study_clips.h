// The noisy clips of a study, made once from a dataset (`mdvae build-dataset`'s folder) with
// the noise protocols of eval/noise_protocols.h, exactly as `mdvae corrupt` makes them
// (resampled to the study's rate, then corrupted), and stored in the study folder:
//   STUDY_DIR/clips/<split>/<protocol>/<take>.npz   (observation schema, ground truth inside)
// Seeds: take k of the split (manifest order) gets base + k, with
//   base = seed + 1000 (2 s + p),  s = 0 for the tuning split, 1 for the evaluated split,
//   p = 0 joints-gaussian, 1 estimator;  pose-params: base = seed + 1000 (4 + s),
// so with the default seed 3000 the val and test clips are the files
// scripts/make-noisy-corpus.sh writes (its bases 3000/4000 for val, 5000/6000 for test).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "eval/noise_protocols.h"

namespace mdvae {

class BodyModel;

// Seed of the index-th take (manifest order) of a split.
uint64_t StudyClipSeed(uint64_t seed, bool tuning_split, NoiseProtocol protocol, int64_t index);

// STUDY_DIR/clips/<split>/<protocol>/<take>.npz
std::string StudyClipPath(const std::string& study_dir, const std::string& split, NoiseProtocol protocol,
                          const std::string& take);

// The takes of `split` in manifest order (DATASET_DIR/manifest.csv). Throws
// mdvae::Error("<manifest>: ...") when the manifest is unreadable or has no take of the split.
std::vector<std::string> SplitTakes(const std::string& dataset_dir, const std::string& split);

// Writes the clip at `path` (atomically) unless a file is there already: DATASET_DIR/<take>.npz
// resampled to fps, then CorruptSequence with the seed. Returns true when it wrote one.
// Throws mdvae::Error naming the take's file for unusable input.
bool MakeStudyClip(const std::string& dataset_dir, const std::string& take, const BodyModel& body,
                   NoiseProtocol protocol, const NoiseOptions& noise, uint64_t seed, double fps,
                   const std::string& path);

}  // namespace mdvae
