// A viewer clip (view/viewer_page.h) from the project's .npz files, as `mdvae view` reads them:
//  - a file with `joints` [N,22,3] (a denoise output, a smoothing baseline, a prior sample): that
//    sequence, with the file's `noise_variance` [N,22] (m^2) where it has one, and its
//    `poses`/`trans`/`betas` as the body for a mesh where it has them;
//  - an observation (a file with `mask` or `gt_joints`, and neither `noise_variance` nor
//    `decoded_joints`, which mark a denoise output): its noisy `joints` (joints whose `mask`
//    is 0 hidden), and `gt_joints` as a sequence of its own labelled "ground truth" (once for
//    several observations of one clip: a ground truth equal to one already shown is skipped);
//  - an AMASS-style take (`poses`/`trans`/`betas`, no `joints`): the body's forward kinematics.
// The frame rate is the files' `fps` (or `mocap_framerate`), 30 when none has one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "view/viewer_page.h"

namespace mdvae {

struct ClipFromFilesOptions {
  // One legend label per file (for an observation, its noisy sequence's); empty: from the file
  // names, less the part every name shares ("estimator.regression" for
  // dataset-1_bye_active_001_estimator.regression.npz beside the observation).
  std::vector<std::string> labels;
  // The sequence the others are measured against: "" = the ground truth when there is one, else
  // the first sequence (no curve for a single sequence); "none"; a 0-based index into the
  // clip's sequences; or a sequence's label.
  std::string reference;
  double fps = 0;         // > 0: play at this rate whatever the files say
  std::string body_path;  // the body model, for takes without joints and for meshes
  bool mesh = false;      // add the mesh of the first sequence with body parameters
  std::string name;       // the clip's name; empty: the reference's (or first) file name
  // What errors about `reference` and `labels` call them ("<name>: ..."); a command passes its
  // flags' names.
  std::string reference_name = "reference";
  std::string labels_name = "labels";
};

// Throws mdvae::Error("<file>: <problem>") for a missing or unreadable file, a file with
// neither `joints` nor `poses`, joints not [N,22,3] or with no finite value, noise_variance or
// mask or gt_joints not matching the joints' frames, files with different frame rates (unless
// options.fps is set), a reference asked for that is not there, sequences of different frame
// counts while there is a reference, more labels than files, or a mesh asked for when no file
// has body parameters.
ViewerClip ViewerClipFromFiles(const std::vector<std::string>& paths, const ClipFromFilesOptions& options);

}  // namespace mdvae
