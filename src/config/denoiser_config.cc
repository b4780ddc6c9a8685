#include "config/denoiser_config.h"

#include <nlohmann/json.hpp>

#include <cmath>

#include "common/error.h"
#include "config/inference_options.h"

namespace mdvae {

void DenoiserConfig::Validate(const std::string& where) const {
  if (observation != "joints3d" && observation != "smpl") {
    throw MakeError(where, "observation must be 'joints3d' or 'smpl', got '", observation, "'");
  }
  if (observation_dim != 66) throw MakeError(where, "observation_dim must be 66, got ", observation_dim);
  if (predictor_hidden < 0) throw MakeError(where, "predictor_hidden must be >= 0");
  if (!(noise_prior_lambda > 0)) throw MakeError(where, "noise_prior_lambda must be > 0");
  if (!(noise_prior_scale_cm > 0)) throw MakeError(where, "noise_prior_scale_cm must be > 0");
  if (!(alpha_floor > 0)) throw MakeError(where, "alpha_floor must be > 0");
  InferenceOptionsOf(*this).Validate(where);
  if (window < 1 || stride < 1) throw MakeError(where, "window and stride must be >= 1");
}

std::string DenoiserConfigToJson(const DenoiserConfig& c) {
  nlohmann::ordered_json j;
  j["observation"] = c.observation;
  j["observation_dim"] = c.observation_dim;
  j["predictor_hidden"] = c.predictor_hidden;
  j["noise_prior_lambda"] = c.noise_prior_lambda;
  j["noise_prior_scale_cm"] = c.noise_prior_scale_cm;
  j["decoder_variance_cm2"] = c.decoder_variance_cm2;
  j["canonical_sigma_frames"] = c.canonical_sigma_frames;
  j["fusion_observation_sigma_frames"] = c.fusion_observation_sigma_frames;
  j["fusion_decoder_sigma_frames"] = c.fusion_decoder_sigma_frames;
  j["fusion_decoder_sharp_speed_m_s"] = c.fusion_decoder_sharp_speed_m_s;
  j["fusion_decoder_sharp_sigma_frames"] = c.fusion_decoder_sharp_sigma_frames;
  j["full_elbo"] = c.full_elbo;
  j["alpha_floor"] = c.alpha_floor;
  j["window"] = c.window;
  j["stride"] = c.stride;
  j["prior_config"] = c.prior_config;
  return j.dump(2) + "\n";
}

DenoiserConfig DenoiserConfigFromJson(const std::string& text, const std::string& where) {
  DenoiserConfig c;
  try {
    const auto j = nlohmann::json::parse(text);
    if (!j.is_object()) throw MakeError(where, "denoiser config must be a JSON object");
    for (const auto& [key, value] : j.items()) {
      if (key == "observation") c.observation = value.get<std::string>();
      else if (key == "observation_dim") c.observation_dim = value.get<int>();
      else if (key == "predictor_hidden") c.predictor_hidden = value.get<int>();
      else if (key == "noise_prior_lambda") c.noise_prior_lambda = value.get<double>();
      else if (key == "noise_prior_scale_cm") c.noise_prior_scale_cm = value.get<double>();
      else if (key == "full_elbo") c.full_elbo = value.get<bool>();
      else if (key == "decoder_variance_cm2") c.decoder_variance_cm2 = value.get<double>();
      else if (key == "canonical_sigma_frames") c.canonical_sigma_frames = value.get<double>();
      else if (key == "fusion_observation_sigma_frames") c.fusion_observation_sigma_frames = value.get<double>();
      else if (key == "fusion_decoder_sigma_frames") c.fusion_decoder_sigma_frames = value.get<double>();
      else if (key == "fusion_decoder_sharp_speed_m_s") c.fusion_decoder_sharp_speed_m_s = value.get<double>();
      else if (key == "fusion_decoder_sharp_sigma_frames") c.fusion_decoder_sharp_sigma_frames = value.get<double>();
      else if (key == "alpha_floor") c.alpha_floor = value.get<double>();
      else if (key == "window") c.window = value.get<int>();
      else if (key == "stride") c.stride = value.get<int>();
      else if (key == "prior_config") c.prior_config = value.get<std::string>();
      else throw MakeError(where, "unknown denoiser config key '", key, "'");
    }
  } catch (const nlohmann::json::exception& e) {
    std::string what = e.what();
    for (char& ch : what) if (ch == '\n') ch = ' ';
    throw MakeError(where, "invalid denoiser config: ", what);
  }
  c.Validate(where);
  return c;
}

}  // namespace mdvae
