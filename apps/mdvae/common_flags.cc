#include "common_flags.h"

#include "common/error.h"
#include "smpl/default_body.h"

DEFINE_string(o, "", "Output file (or folder, where the command says so)");
DEFINE_string(body, "", "SMPL-family body model .npz (default: data/body/neutral.npz or $MDVAE_BODY)");
DEFINE_string(joint_map, "", "JSON joint map: BVH joint name -> body joint name (see README)");
DEFINE_string(model, "", "Trained model folder");
DEFINE_string(config, "cpu", "Network config: 'cpu', 'paper', 'tiny' or a config file");
DEFINE_int32(seed, 0, "Random seed");
DEFINE_int32(threads, 0,
             "Threads for LibTorch and OpenBLAS (0: all cores; denoise --mode regression keeps LibTorch "
             "at 1 and shares these between --regression_workers pipelines and OpenBLAS)");
DEFINE_bool(progress, true, "Show progress bars on stderr");
DEFINE_bool(resume, false,
            "train: continue RUN_DIR/checkpoint.npz exactly; finetune: continue MODEL_DIR/checkpoint.npz "
            "from its last finished epoch");
DEFINE_double(time_budget_minutes, 0.0,
              "train: stop cleanly with a checkpoint after this wall time; finetune: stop after the epoch "
              "that reaches it (0: no limit; --resume continues)");
DEFINE_string(noisy, "",
              "finetune: folder(s), comma-separated, of noisy observation .npz files (docs/denoising.md); "
              "evaluate: the noisy input (file or folder) to score beside the prediction");
DEFINE_double(decoder_variance_cm2, 0.0,
              "finetune: sigma_x^2 of Eq. 11 to store in the denoiser (cm^2 per coordinate; 0: 1, the "
              "seed's; `mdvae reconstruct` measures it); denoise: override the model's (0: keep)");

DEFINE_double(canonical_sigma_frames, -1.0,
              "finetune: Gaussian sigma (frames) of the joint smoothing whose IK sets each window's canonical "
              "frame, stored in the denoiser (-1: 3; 0: the raw observation); denoise: override the model's "
              "(-1: keep)");

DEFINE_double(fusion_observation_sigma_frames, -1.0,
              "Temporal fusion (docs/denoising.md): Gaussian sigma (frames at 30 Hz) over which Eq. 11 pools "
              "the observation's residuals; 0 with --fusion_decoder_sigma_frames 0: Eq. 11 frame by frame. "
              "finetune stores it (-1: 3); denoise overrides the model's (-1: keep)");
DEFINE_double(fusion_decoder_sigma_frames, -1.0,
              "Temporal fusion: Gaussian sigma (frames at 30 Hz) of the decoded motion's smoothing before "
              "fusion. finetune stores it (-1: 3); denoise overrides the model's (-1: keep)");
DEFINE_double(fusion_decoder_sharp_speed_m_s, -1.0,
              "Temporal fusion: joint speed (m/s) at which the decoded motion's smoothing is half undone, "
              "so that fast limbs keep the decoder's acceleration (0: smooth everywhere). finetune stores "
              "it (-1: 0); denoise overrides the model's (-1: keep)");

namespace mdvae::app {

std::string BodyPathFromFlags() { return ResolveBodyPath(FLAGS_body); }

InferenceOverrides InferenceOverridesFromFlags() {
  InferenceOverrides o;
  o.decoder_variance_cm2 = FLAGS_decoder_variance_cm2;
  o.canonical_sigma_frames = FLAGS_canonical_sigma_frames;
  o.fusion_observation_sigma_frames = FLAGS_fusion_observation_sigma_frames;
  o.fusion_decoder_sigma_frames = FLAGS_fusion_decoder_sigma_frames;
  o.fusion_decoder_sharp_speed_m_s = FLAGS_fusion_decoder_sharp_speed_m_s;
  return o;
}

std::string RequireOutputFlag(const std::string& command) {
  if (FLAGS_o.empty()) throw Error(command, "-o OUTPUT is required");
  return FLAGS_o;
}

}  // namespace mdvae::app
