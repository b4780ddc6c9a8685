// The methods a study compares, as named on the command line:
//   noisy                       the noisy input itself (the reference every method must beat)
//   regression                  `denoise --mode regression`
//   optimize:N, finetune-clip:N denoise modes with an iteration budget N ("optimize" alone: 100,
//                               "finetune-clip" alone: 50, as `denoise`)
//   gaussian, savgol, one-euro, butterworth, kalman   the classical baselines (study/baselines.h),
//                               each tuned on the validation split
//   baselines                   all five baselines
// A list is comma-separated, and a bare number continues the budgets of the method before it:
// "optimize:1,3,10" is optimize:1, optimize:3, optimize:10.
#pragma once

#include <string>
#include <vector>

#include "denoise/denoise_options.h"

namespace mdvae {

enum class BaselineKind { kGaussian, kSavitzkyGolay, kOneEuro, kButterworth, kKalman };

// "gaussian" | "savgol" | "one-euro" | "butterworth" | "kalman".
std::string BaselineName(BaselineKind kind);

enum class StudyMethodKind { kNoisyInput, kDenoise, kBaseline };

struct StudyMethod {
  std::string name;  // as written in the CSV: "noisy", "regression", "optimize:10", "savgol", ...
  StudyMethodKind kind = StudyMethodKind::kNoisyInput;
  DenoiseMode mode = DenoiseMode::kRegression;  // kDenoise
  int iterations = 0;                           // kDenoise optimize / finetune-clip: the budget
  BaselineKind baseline = BaselineKind::kGaussian;  // kBaseline
};

// Parses a method list; duplicates are dropped (first kept). Throws
// mdvae::Error("<where>: unknown method 'x' (...)") and for a bad budget.
std::vector<StudyMethod> ParseStudyMethods(const std::string& list, const std::string& where);

// True for methods that need the denoiser (a study without them loads no model).
bool NeedsModel(const std::vector<StudyMethod>& methods);

}  // namespace mdvae
