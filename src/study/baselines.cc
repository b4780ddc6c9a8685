#include "study/baselines.h"

#include <sstream>

namespace mdvae {

std::string BaselineParamString(const BaselineParams& p) {
  std::ostringstream s;
  switch (p.kind) {
    case BaselineKind::kGaussian: s << "sigma_frames=" << p.gaussian.sigma_frames; break;
    case BaselineKind::kSavitzkyGolay: s << "window=" << p.savgol.window << " order=" << p.savgol.order; break;
    case BaselineKind::kOneEuro:
      s << "min_cutoff_hz=" << p.one_euro.min_cutoff_hz << " beta=" << p.one_euro.beta;
      break;
    case BaselineKind::kButterworth:
      s << "order=" << p.butterworth.order << " cutoff_hz=" << p.butterworth.cutoff_hz;
      break;
    case BaselineKind::kKalman:
      s << "q=" << p.kalman.process_noise << " r=" << p.kalman.measurement_noise;
      break;
  }
  return s.str();
}

std::vector<BaselineParams> BaselineGrid(BaselineKind kind, double fps) {
  std::vector<BaselineParams> grid;
  BaselineParams p;
  p.kind = kind;
  switch (kind) {
    case BaselineKind::kGaussian:
      for (double s : {1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0}) {
        p.gaussian.sigma_frames = s;
        grid.push_back(p);
      }
      break;
    case BaselineKind::kSavitzkyGolay:
      for (int w : {5, 9, 13, 17, 25, 33, 45}) {
        for (int o : {2, 4}) {
          p.savgol = {w, o};
          grid.push_back(p);
        }
      }
      break;
    case BaselineKind::kOneEuro:
      for (double c : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0}) {
        for (double b : {0.0, 0.5, 2.0, 8.0, 32.0}) {
          p.one_euro = {c, b, 1.0};
          grid.push_back(p);
        }
      }
      break;
    case BaselineKind::kButterworth:
      for (int o : {2, 4}) {
        for (double c : {1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0}) {
          if (!(c < fps / 2)) continue;
          p.butterworth = {o, c};
          grid.push_back(p);
        }
      }
      break;
    case BaselineKind::kKalman:
      for (double q : {0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0}) {
        p.kalman.process_noise = q;
        p.kalman.measurement_noise = 0.0016;
        grid.push_back(p);
      }
      break;
  }
  return grid;
}

torch::Tensor RunBaseline(const BaselineParams& p, const torch::Tensor& joints, const torch::Tensor& mask,
                          double fps) {
  switch (p.kind) {
    case BaselineKind::kGaussian: return GaussianSmoothJoints(joints, mask, p.gaussian);
    case BaselineKind::kSavitzkyGolay: return SavitzkyGolayJoints(joints, mask, p.savgol);
    case BaselineKind::kOneEuro: return OneEuroJoints(joints, mask, fps, p.one_euro);
    case BaselineKind::kButterworth: return ButterworthJoints(joints, mask, fps, p.butterworth);
    case BaselineKind::kKalman: return KalmanSmoothJoints(joints, mask, fps, p.kalman);
  }
  return {};
}

}  // namespace mdvae
