// Inputs of a `mdvae train` / `mdvae finetune` run of a few seconds, for CLI tests: a dataset folder
// of random takes and a folder of noisy joint clips of the open body.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "denoise/denoise_test_util.h"
#include "denoise/observation.h"
#include "motion/motion_sequence.h"
#include "motion/motion_test_helpers.h"
#include "smpl/body_model.h"
#include "test_support.h"

namespace mdvae::testing {

// A dataset folder of four 70-frame random takes (three to train on, one to validate).
inline std::string TinyDataset() {
  const std::string dir = TempDir() + "/data";
  std::filesystem::create_directories(dir);
  std::ofstream manifest(dir + "/manifest.csv");
  manifest << "take,source,frames,fps,split\n";
  for (int i = 0; i < 4; ++i) {
    const std::string take = "take" + std::to_string(i);
    MotionSequence s = RandomSequence(70, 30.0, 0, 100 + i, 10);
    s.pose_body *= 0.2;  // a body in reach of a walk, not a contortion
    WriteAmass(dir + "/" + take + ".npz", s);
    manifest << take << ",synthetic,70,30," << (i < 3 ? "train" : "val") << "\n";
  }
  return dir;
}

inline std::string TrainLine(const std::string& data, const std::string& run, const std::string& extra) {
  return "\"$MDVAE\" train --config tiny --data '" + data + "' --out '" + run +
         "' --stride 2 --progress=false " + extra;
}

// Three noisy 50-frame clips of the open body (two to fine-tune on, one to validate) in `dir`.
inline void WriteTinyNoisyClips(const std::string& dir) {
  const BodyModel body = BodyModel::Load(std::string(MDVAE_SOURCE_DIR) + "/data/body/neutral.npz");
  std::filesystem::create_directories(dir);
  for (int i = 0; i < 3; ++i) {
    WriteObservation(dir + "/clip" + std::to_string(i) + ".npz",
                     denoise_test::NoisyJointObservation(denoise_test::SyntheticMotion(50, 30.0, 0.5 * i), body,
                                                         0.02, 7 + i));
  }
}

inline std::string FinetuneLine(const std::string& prior, const std::string& noisy, const std::string& model,
                                const std::string& extra) {
  return "\"$MDVAE\" finetune --prior '" + prior + "' --noisy '" + noisy + "' -o '" + model +
         "' --finetune_stride 2 --finetune_batch_size 4 --progress=false " + extra;
}

}  // namespace mdvae::testing
