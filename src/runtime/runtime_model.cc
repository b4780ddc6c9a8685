#include "runtime/runtime_model.h"

#include "common/error.h"
#include "config/model_folder.h"
#include "io/npz_select.h"

namespace mdvae {
namespace {

constexpr const char* kModelPrefix = "model/";

// A weight the regression network reads: the latent prior d_z (dvae.prior.*) is not evaluated
// in regression (nn/regression_network.h).
bool IsRegressionWeight(const std::string& key) {
  return key.rfind(kModelPrefix, 0) == 0 && key.rfind("model/dvae.prior.", 0) != 0;
}

}  // namespace

RuntimeModel LoadRuntimeModel(const std::string& model_dir) {
  RuntimeModel m;
  m.dir = model_dir;
  m.checkpoint = FindDenoiserCheckpoint(model_dir);
  const std::string& path = m.checkpoint;
  // The configs and the weights the regression network reads, inflated on two threads.
  NpzReadOptions read;
  read.wanted = [](const std::string& key) {
    return key == "config" || key == "prior_config" || IsRegressionWeight(key);
  };
  read.threads = 2;
  // The stored float32 weights are viewed in the mapped file, not copied: the network's layers
  // keep the mapping alive and read them there (nn/weight_array.h). Others (a deflated file of
  // before 0.17.0, another dtype) are parsed and converted.
  const NpzSelectedViews npz = ReadNpzSelectedViews(path, read);
  m.prior = DvaeConfigFromJson(npz.arrays.Get("prior_config").text, path + ": 'prior_config'");
  m.config = FolderDenoiserConfig(model_dir, DenoiserConfigFromJson(npz.arrays.Get("config").text, path + ": 'config'"));
  if (m.config.observation != "joints3d") {
    throw MakeError(model_dir, "observation '", m.config.observation,
                    "': the runtime denoises joint observations; use mdvae denoise for this model");
  }
  NamedWeights weights;
  const size_t prefix = std::string(kModelPrefix).size();
  for (const auto& [key, view] : npz.float32) {
    if (!IsRegressionWeight(key)) continue;
    WeightArray w;
    w.shape = view.shape;
    w.view = view.data;
    w.keep = npz.file;
    weights.emplace(key.substr(prefix), std::move(w));
  }
  for (const std::string& key : npz.arrays.Keys()) {
    if (!IsRegressionWeight(key)) continue;
    const NpyArray& a = npz.arrays.Numeric(key);
    WeightArray w;
    w.shape = a.shape;
    w.values = a.ToFloats(path + ": key '" + key + "'");
    weights.emplace(key.substr(prefix), std::move(w));
  }
  try {
    m.network = std::make_shared<const RegressionNetwork>(weights, RegressionNetworkConfigOf(m.prior, m.config));
  } catch (const Error& e) {
    throw MakeError(path, "not a regression denoiser checkpoint (", e.what(), ")");
  }
  return m;
}

}  // namespace mdvae
