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
namespace mdvae::app {

std::string BodyPathFromFlags() { return ResolveBodyPath(FLAGS_body); }

std::string RequireOutputFlag(const std::string& command) {
  if (FLAGS_o.empty()) throw Error(command, "-o OUTPUT is required");
  return FLAGS_o;
}

}  // namespace mdvae::app
