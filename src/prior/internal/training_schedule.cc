#include "prior/internal/training_schedule.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace mdvae {

std::vector<int> MultiStepSchedule::ScaledMilestones() const {
  if (total_epochs <= 0) throw MakeError("MultiStepSchedule", "total_epochs must be positive, got ", total_epochs);
  std::vector<int> out;
  for (const int m : milestones) {
    out.push_back(static_cast<int>(std::lround(static_cast<double>(m) * total_epochs / kReferenceEpochs)));
  }
  return out;
}

double MultiStepSchedule::LearningRate(int epoch) const {
  double lr = base_lr;
  for (const int m : ScaledMilestones()) {
    if (epoch >= m) lr *= gamma;
  }
  return lr;
}

double KlAnnealingWeight(double progress, int total_epochs, int anneal_epochs_of_200) {
  if (total_epochs <= 0) throw MakeError("KlAnnealingWeight", "total_epochs must be positive, got ", total_epochs);
  const double span = static_cast<double>(anneal_epochs_of_200) * total_epochs / kReferenceEpochs;
  if (span <= 0) return 1.0;
  return std::clamp(progress / span, 0.0, 1.0);
}

void SetLearningRate(torch::optim::Optimizer& optimizer, double lr) {
  for (auto& group : optimizer.param_groups()) group.options().set_lr(lr);
}

}  // namespace mdvae
