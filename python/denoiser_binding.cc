// mdvae.Denoiser: a shipped model folder and a body, loaded once; denoise() builds one
// Observation over the caller's arrays and calls the library's one Denoise
// (denoise/denoise.h), as `mdvae denoise` does for a file. The result dict holds the arrays
// of the .npz that command writes (denoise/denoise_result.h), under the same keys.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>

#include "bindings.h"
#include "common/error.h"
#include "denoise/denoise.h"
#include "denoise/denoiser_checkpoint.h"
#include "eval/smpl_params.h"
#include "numpy_tensor.h"
#include "smpl/body_model.h"
#include "smpl/default_body.h"

namespace mdvae::python {
namespace {

// The keyword arguments of denoise(), parsed once into the library's options.
struct DenoiseArgs {
  std::string mode = "regression";
  int64_t stride = 15;
  bool export_fit = true;
  int opt_iterations = 100;
  int finetune_clip_iterations = 50;
  uint64_t seed = 0;
  int network_threads = 1;
};

DenoiseOptions OptionsOf(const DenoiseArgs& a) {
  DenoiseOptions o;
  o.mode = ParseDenoiseMode(a.mode, "mode");
  o.stride = a.stride;
  o.network_threads = a.network_threads;
  o.workers = 1;  // one observation: one pipeline
  o.latent_fit.solver.max_num_iterations = a.opt_iterations;
  o.latent_fit.log = false;  // the summary line is returned instead
  o.finetune_clip.iterations = a.finetune_clip_iterations;
  o.finetune_clip.seed = a.seed;
  o.export_fit.enabled = a.export_fit;
  return o;  // Denoise validates it ("denoise options: ...")
}

// The arrays WriteDenoiseResult writes, under its keys, with the mask as bool.
py::dict ResultDict(const DenoiseResult& r, const std::string& summary) {
  py::dict out;
  const SmplParams motion = ParamsFromSequence(r.motion);
  out["poses"] = ToNumpy(motion.poses);
  out["trans"] = ToNumpy(motion.trans);
  out["betas"] = ToNumpy(motion.betas);
  out["joints"] = ToNumpy(r.joints);
  if (r.motion_joints.defined()) out["motion_joints"] = ToNumpy(r.motion_joints);
  out["decoded_joints"] = ToNumpy(r.decoded_joints);
  if (r.decoded_motion.root_orient.defined()) {
    const SmplParams decoded = ParamsFromSequence(r.decoded_motion);
    out["decoded_poses"] = ToNumpy(decoded.poses);
    out["decoded_trans"] = ToNumpy(decoded.trans);
    out["decoded_betas"] = ToNumpy(decoded.betas);
  }
  out["noise_variance"] = ToNumpy(r.noise_variance);
  out["mask"] = ToNumpy(r.mask.to(torch::kBool));
  out["fps"] = r.fps;
  out["summary"] = summary;  // the mode's summary line (empty for regression)
  return out;
}

class Denoiser {
 public:
  // The model first, then the body, as `mdvae denoise` reads them (so a missing model folder
  // is reported first); the body in float32, the CLI's.
  Denoiser(const std::string& model_dir, const std::string& body)
      : model_dir_(model_dir),
        model_(LoadDenoiserFolder(model_dir)),
        body_path_(ResolveBodyPath(body)),
        body_(BodyModel::Load(body_path_)) {
    CheckModelMatchesBody(model_, body_, model_dir_);
    if (model_->config().observation != "joints3d") {
      throw MakeError(model_dir_, "denoises '", model_->config().observation,
                      "' observations; the Python module takes 3D joints only");
    }
  }

  py::dict Denoise(const py::handle& joints, double fps, const py::handle& mask, const py::handle& betas,
                   const DenoiseArgs& args, const std::string& name) const {
    Observation obs;
    // The caller's arrays stay alive (and unconverted where possible) for the call.
    const ArrayView joints_view = RealArray(joints, "joints", name);
    std::optional<ArrayView> mask_view, betas_view;
    obs.joints = joints_view.tensor;
    obs.fps = fps;
    if (!mask.is_none()) {
      mask_view = MaskArray(mask, "mask", name);
      obs.mask = mask_view->tensor;
    }
    if (!betas.is_none()) {
      betas_view = RealArray(betas, "betas", name);
      // Betas are kept in the result (its `betas` when not re-estimated): an owned copy.
      obs.betas = betas_view->tensor.to(torch::kFloat64, false, /*copy=*/true).reshape({-1});
    }
    DenoiseResult result;
    DenoiseSummary summary;
    {
      py::gil_scoped_release release;
      if (!obs.mask.defined() && obs.joints.dim() > 0) {
        obs.mask = torch::ones({obs.joints.size(0), kObservedJoints}, torch::kBool);
      }
      result = mdvae::Denoise(model_, body_, obs, name, OptionsOf(args), &summary);
    }
    return ResultDict(result, summary.OneLine());
  }

  const std::string& model_dir() const { return model_dir_; }
  const std::string& body_path() const { return body_path_; }
  py::dict Inference() const {
    const InferenceOptions o = InferenceOptionsOf(model_->config());
    py::dict d;
    d["decoder_variance_cm2"] = o.decoder_variance_cm2;
    d["canonical_sigma_frames"] = o.canonical_sigma_frames;
    d["fusion_observation_sigma_frames"] = o.fusion_observation_sigma_frames;
    d["fusion_decoder_sigma_frames"] = o.fusion_decoder_sigma_frames;
    d["fusion_decoder_sharp_speed_m_s"] = o.fusion_decoder_sharp_speed_m_s;
    d["fusion_decoder_sharp_sigma_frames"] = o.fusion_decoder_sharp_sigma_frames;
    return d;
  }

 private:
  std::string model_dir_;
  MotionDenoiser model_;
  std::string body_path_;
  BodyModel body_;
};

}  // namespace

void BindDenoiser(py::module_& m) {
  py::class_<Denoiser>(m, "Denoiser",
                       "A fine-tuned denoiser folder (e.g. data/models/default) and the body it runs with.")
      .def(py::init([](const std::string& model_dir, const std::optional<std::string>& body) {
             py::gil_scoped_release release;  // reading the weights takes a while
             return new Denoiser(model_dir, body.value_or(""));
           }),
           py::arg("model_dir"), py::arg("body") = py::none(),
           "Loads MODEL_DIR (best.npz or checkpoint.npz, denoiser.json) and the body model .npz\n"
           "(default: $MDVAE_BODY, else data/body/neutral.npz of the source tree).")
      .def(
          "denoise",
          [](const Denoiser& d, const py::handle& joints, double fps, const py::handle& mask,
             const py::handle& betas, const std::string& mode, int64_t stride, bool export_fit,
             int opt_iterations, int finetune_clip_iterations, uint64_t seed, int network_threads,
             const std::string& name) {
            const DenoiseArgs args{mode, stride, export_fit, opt_iterations, finetune_clip_iterations, seed,
                                   network_threads};
            return d.Denoise(joints, fps, mask, betas, args, name);
          },
          py::arg("joints"), py::arg("fps") = 30.0, py::arg("mask") = py::none(), py::arg("betas") = py::none(),
          py::arg("mode") = "regression", py::arg("stride") = 15, py::arg("export_fit") = true,
          py::arg("opt_iterations") = 100, py::arg("finetune_clip_iterations") = 50, py::arg("seed") = 0,
          py::arg("network_threads") = 1, py::arg("name") = "denoise",
          "Denoises joints [N,22,3] (metres, world z up; NaN or mask 0 = missing) at `fps`.\n"
          "mask [N,22] (bool or numbers, nonzero = observed), betas [B] the observed shape (default:\n"
          "fitted to the bone lengths). mode 'regression' | 'optimize' | 'finetune-clip' and the rest\n"
          "as `mdvae denoise`'s flags (--denoise_stride, --export_fit, --opt_iterations,\n"
          "--finetune_clip_iterations, --seed, --network_threads); `name` starts error messages.\n"
          "Returns a dict of the output .npz's arrays (float64; mask bool): joints, motion_joints,\n"
          "decoded_joints [N,22,3]; poses [N,156], trans [N,3], betas [B] (the exported motion);\n"
          "decoded_poses/decoded_trans/decoded_betas; noise_variance [N,22] (m^2); mask [N,22];\n"
          "fps (float) and summary (str, the mode's summary line).")
      .def("__repr__",
           [](const Denoiser& d) { return "mdvae.Denoiser('" + d.model_dir() + "', body='" + d.body_path() + "')"; })
      .def_property_readonly("model_dir", &Denoiser::model_dir)
      .def_property_readonly("body_path", &Denoiser::body_path)
      .def_property_readonly("inference", &Denoiser::Inference,
                             "The model's inference settings (MODEL_DIR/denoiser.json).");
}

}  // namespace mdvae::python
