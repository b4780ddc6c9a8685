#include "denoise/denoise_summary.h"

#include <nlohmann/json.hpp>
#include <sstream>

namespace mdvae {
namespace {

nlohmann::ordered_json TermsJson(const LatentFitTerms& t) {
  nlohmann::ordered_json j;
  j["data_initial"] = t.data_initial;
  j["data_motion"] = t.data_motion;
  j["motion_prior"] = t.motion_prior;
  return j;
}

// "segment k/K: " + each segment's line (those that have one), joined by newlines.
std::string SegmentLines(const std::vector<DenoiseSummary>& segments) {
  std::string out;
  for (size_t k = 0; k < segments.size(); ++k) {
    const std::string l = segments[k].OneLine();
    if (l.empty()) continue;
    out += (out.empty() ? "" : "\n") + ("segment " + std::to_string(k + 1) + "/" + std::to_string(segments.size()) +
                                        ": ") + l;
  }
  return out;
}

}  // namespace

int LatentFitSummary::iterations() const {
  return solver.iterations.empty() ? 0 : static_cast<int>(solver.iterations.size()) - 1;
}

std::string LatentFitSummary::OneLine() const {
  std::ostringstream s;
  s << "latent fit: " << windows << " window(s), " << parameters << " parameters, warm start "
    << LatentWarmStartName(warm_start) << ", " << LineSearchDirectionName(solver.line_search_direction_type)
    << ": cost " << initial_cost << " -> " << final_cost << " in " << iterations() << " iterations ("
    << solver.num_gradient_evaluations << " gradients), " << solver.total_time_in_seconds << " s, "
    << ceres::TerminationTypeToString(solver.termination_type) << " (" << solver.message << ")";
  return s.str();
}

std::string LatentFitSummary::ToJson() const {
  nlohmann::ordered_json j;
  j["mode"] = DenoiseModeName(DenoiseMode::kOptimize);
  j["warm_start"] = LatentWarmStartName(warm_start);
  j["line_search"] = LineSearchDirectionName(solver.line_search_direction_type);
  j["windows"] = windows;
  j["parameters"] = parameters;
  j["iterations"] = iterations();
  j["cost_evaluations"] = solver.num_cost_evaluations;
  j["gradient_evaluations"] = solver.num_gradient_evaluations;
  j["initial_cost"] = initial_cost;
  j["final_cost"] = final_cost;
  j["initial_terms"] = TermsJson(initial_terms);
  j["final_terms"] = TermsJson(final_terms);
  j["termination"] = ceres::TerminationTypeToString(solver.termination_type);
  j["message"] = solver.message;
  j["warm_start_seconds"] = warm_start_seconds;
  j["solve_seconds"] = solver.total_time_in_seconds;
  return j.dump(2) + "\n";
}

std::string ClipFinetuneSummary::OneLine() const {
  std::ostringstream s;
  s << "finetune-clip: " << windows << " window(s), " << iterations << " iterations, loss " << initial_loss
    << " -> " << final_loss << ", " << seconds << " s";
  return s.str();
}

std::string ClipFinetuneSummary::ToJson() const {
  nlohmann::ordered_json j;
  j["mode"] = DenoiseModeName(DenoiseMode::kFinetuneClip);
  j["windows"] = windows;
  j["iterations"] = iterations;
  j["initial_loss"] = initial_loss;
  j["final_loss"] = final_loss;
  j["seconds"] = seconds;
  return j.dump(2) + "\n";
}

std::string DenoiseSummary::OneLine() const {
  if (!segments.empty()) return SegmentLines(segments);
  switch (mode) {
    case DenoiseMode::kOptimize: return latent_fit.OneLine();
    case DenoiseMode::kFinetuneClip: return finetune_clip.OneLine();
    case DenoiseMode::kRegression: break;
  }
  return "";
}

std::string DenoiseSummary::ToJson() const {
  if (!segments.empty()) {
    nlohmann::ordered_json j;
    j["mode"] = DenoiseModeName(mode);
    j["segments"] = nlohmann::ordered_json::array();
    for (const auto& s : segments) j["segments"].push_back(nlohmann::ordered_json::parse(s.ToJson()));
    return j.dump(2) + "\n";
  }
  switch (mode) {
    case DenoiseMode::kOptimize: return latent_fit.ToJson();
    case DenoiseMode::kFinetuneClip: return finetune_clip.ToJson();
    case DenoiseMode::kRegression: break;
  }
  nlohmann::ordered_json j;
  j["mode"] = DenoiseModeName(mode);
  return j.dump(2) + "\n";
}

}  // namespace mdvae
