#include "eval/motion_metrics.h"

#include <cmath>
#include <limits>

#include "eval/acceleration.h"
#include "eval/internal/finite_points.h"
#include "eval/position_error.h"
#include "eval/procrustes.h"

namespace mdvae {

MotionMetrics ScoreMotion(const ScoredMotion& pred, const ScoredMotion& gt, double fps,
                          const FootContactOptions& contact, double runtime_s) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CheckSamePointShape(pred.joints, gt.joints, "joints");
  MotionMetrics m;
  m.frames = pred.joints.size(0);
  m.mpjpe_mm = MpjpeMm(pred.joints, gt.joints);
  m.pa_mpjpe_mm = PaMpjpeMm(pred.joints, gt.joints);
  m.v2v_mm = (pred.vertices.defined() && gt.vertices.defined()) ? V2vMm(pred.vertices, gt.vertices) : nan;
  const AccelerationError ae = AccelerationErrorVsGt(pred.joints, gt.joints, fps);
  m.accel_error_m_s2 = ae.m_per_s2;
  m.accel_error_mm_frame2 = ae.mm_per_frame2;
  m.accel_m_s2 = MeanAccelerationMagnitude(pred.joints, fps);
  m.skate_m_s = MeasureFootSkating(pred.joints, gt.joints, fps, contact).mean_speed_m_s;
  m.runtime_ms_per_frame =
      (std::isfinite(runtime_s) && m.frames > 0) ? 1000.0 * runtime_s / static_cast<double>(m.frames) : nan;
  return m;
}

}  // namespace mdvae
