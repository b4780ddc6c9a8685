#include "prior/prior_motion_sampler.h"

#include <algorithm>

#include "common/error.h"
#include "motion/canonical_frame.h"
#include "motion/motion_state.h"

namespace mdvae {
namespace {

void CheckJoints(const torch::Tensor& joints, int64_t dims, const char* what) {
  if (joints.dim() != dims || joints.size(-2) != 22 || joints.size(-1) != 3 || joints.size(-3) < 1) {
    throw MakeError("prior sampler", what, " must be ", dims == 3 ? "[F,22,3]" : "[K,F,22,3]", ", got ",
                    joints.sizes());
  }
}

// FloorDistance of each candidate of joints [K,F,22,3] -> [K].
torch::Tensor CandidateFloorDistances(const torch::Tensor& joints, double floor_z) {
  return (LowestFootHeights(joints.to(torch::kFloat64)) - floor_z).abs().mean(-1);
}

}  // namespace

double FloorDistance(const torch::Tensor& joints, double floor_z) {
  CheckJoints(joints, 3, "joints");
  return CandidateFloorDistances(joints.unsqueeze(0), floor_z)[0].item<double>();
}

int64_t ClosestToFloor(const torch::Tensor& joints, double floor_z) {
  CheckJoints(joints, 4, "candidate joints");
  if (joints.size(0) < 1) throw MakeError("prior sampler", "no candidates");
  return CandidateFloorDistances(joints, floor_z).argmin().item<int64_t>();  // the first of equal minima
}

torch::Tensor SampleMotionFromPrior(MotionDvae& model, const torch::Tensor& x0,
                                    const PriorMotionSamplerOptions& options, at::Generator generator,
                                    PriorMotionSamplerSummary* summary) {
  if (options.frames < 2) throw MakeError("prior sampler", "frames must be >= 2, got ", options.frames);
  if (options.candidates < 1) {
    throw MakeError("prior sampler", "candidates must be >= 1, got ", options.candidates);
  }
  if (x0.dim() != 2 || x0.size(0) != 1 || x0.size(1) != model->config().state_dim) {
    throw MakeError("prior sampler", "x0 must be [1,", model->config().state_dim, "], got ", x0.sizes());
  }
  torch::NoGradGuard no_grad;
  const int64_t T = model->config().window;
  const double floor_z = LowestFootHeights(UnpackState(x0.to(torch::kFloat64)).joints)[0].item<double>();
  if (summary != nullptr) *summary = PriorMotionSamplerSummary{};
  std::vector<torch::Tensor> world{x0};
  int64_t have = 1;
  while (have < options.frames) {
    const CanonicalState c = CanonicalizeState(world.back().narrow(0, world.back().size(0) - 1, 1));
    const int64_t steps = std::min<int64_t>(T, options.frames - have);
    const torch::Tensor start = c.x.expand({options.candidates, c.x.size(1)}).contiguous();
    const PriorRollout roll = model->SamplePrior(start, steps, generator);  // [K,steps,D], canonical
    const torch::Tensor drawn = TransformState(c.transform.Inverse(), roll.decoded.mu_x);  // world
    int64_t keep = 0;
    if (options.candidates > 1 || summary != nullptr) {
      // ClosestToFloor's choice, from the distances the summary reports too.
      const auto distance = CandidateFloorDistances(UnpackState(drawn).joints, floor_z);  // [K]
      keep = distance.argmin().item<int64_t>();
      if (summary != nullptr) {
        summary->kept_floor_distance_m.push_back(distance[keep].item<double>());
        summary->mean_floor_distance_m.push_back(distance.mean().item<double>());
      }
    }
    world.push_back(drawn[keep]);
    have += steps;
    if (summary != nullptr) ++summary->windows;
  }
  return torch::cat(world, 0);
}

}  // namespace mdvae
