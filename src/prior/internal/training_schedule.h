// Learning-rate and KL-weight schedules of Motion-DVAE training (seed Sec. 1.4,
// following HuMoR): 200 epochs, learning rate halved at epochs 50, 80 and 140,
// KL weight annealed from 0 to 1 over the first 50 epochs. Shorter (or longer)
// runs scale every milestone by total_epochs / 200.
#pragma once

#include <vector>

#include <torch/torch.h>

namespace mdvae {

constexpr int kReferenceEpochs = 200;

struct MultiStepSchedule {
  double base_lr = 1e-4;
  std::vector<int> milestones = {50, 80, 140};  // in epochs of a kReferenceEpochs run
  double gamma = 0.5;
  int total_epochs = kReferenceEpochs;

  // base_lr * gamma^(number of scaled milestones <= epoch); epoch is 0-based.
  // A milestone m becomes round(m * total_epochs / kReferenceEpochs).
  double LearningRate(int epoch) const;
  std::vector<int> ScaledMilestones() const;
};

// Linear 0 -> 1 over the first 50/200 of the run, then 1. `progress` is the
// fractional epoch (epoch + batch / batches_per_epoch) so the weight also
// rises within epochs of a short run.
double KlAnnealingWeight(double progress, int total_epochs, int anneal_epochs_of_200 = 50);

// Sets the learning rate of every parameter group.
void SetLearningRate(torch::optim::Optimizer& optimizer, double lr);

}  // namespace mdvae
