// The evaluation metrics of docs/evaluation.md (src/eval/) as functions of numpy arrays:
// joints [N,J>=22,3] in metres (joints 0..21 scored; NaN entries excluded, as `mdvae evaluate`
// excludes missing ones), vertices [N,V,3].
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <optional>
#include <string>

#include "bindings.h"
#include "eval/acceleration.h"
#include "eval/foot_skating.h"
#include "eval/motion_metrics.h"
#include "eval/position_error.h"
#include "eval/procrustes.h"
#include "numpy_tensor.h"

namespace mdvae::python {
namespace {

// f(pred, gt) on views of both arrays, without the GIL.
template <typename F>
auto OfTwo(const py::handle& a, const char* a_name, const py::handle& b, const char* b_name, const char* where,
           F f) {
  const ArrayView av = RealArray(a, a_name, where), bv = RealArray(b, b_name, where);
  py::gil_scoped_release release;
  return f(av.tensor, bv.tensor);
}

FootContactOptions ContactOptions(double height_margin, double max_vertical_speed) {
  FootContactOptions o;
  o.height_margin = height_margin;
  o.max_vertical_speed = max_vertical_speed;
  return o;
}

}  // namespace

void BindMetrics(py::module_& m) {
  m.def(
      "mpjpe_mm",
      [](const py::handle& pred, const py::handle& gt) {
        return OfTwo(pred, "pred", gt, "gt", "MPJPE", [](const auto& p, const auto& g) { return MpjpeMm(p, g); });
      },
      py::arg("pred"), py::arg("gt"), "Mean per-joint position error (mm) over joints 0..21.");
  m.def(
      "pa_mpjpe_mm",
      [](const py::handle& pred, const py::handle& gt) {
        return OfTwo(pred, "pred", gt, "gt", "PA-MPJPE", [](const auto& p, const auto& g) { return PaMpjpeMm(p, g); });
      },
      py::arg("pred"), py::arg("gt"), "MPJPE (mm) after a per-frame similarity (Umeyama) alignment.");
  m.def(
      "v2v_mm",
      [](const py::handle& pred, const py::handle& gt) {
        return OfTwo(pred, "pred", gt, "gt", "V2V", [](const auto& p, const auto& g) { return V2vMm(p, g); });
      },
      py::arg("pred_vertices"), py::arg("gt_vertices"), "Mean vertex error (mm) of meshes [N,V,3].");
  m.def(
      "acceleration_error",
      [](const py::handle& pred, const py::handle& gt, double fps) {
        const AccelerationError e =
            OfTwo(pred, "pred", gt, "gt", "acceleration error",
                  [fps](const auto& p, const auto& g) { return AccelerationErrorVsGt(p, g, fps); });
        py::dict d;
        d["m_per_s2"] = e.m_per_s2;
        d["mm_per_frame2"] = e.mm_per_frame2;
        return d;
      },
      py::arg("pred"), py::arg("gt"), py::arg("fps") = 30.0,
      "Mean ||a_pred - a_gt|| of the second differences: {'m_per_s2', 'mm_per_frame2'}.");
  m.def(
      "acceleration_m_s2",
      [](const py::handle& joints, double fps) {
        const ArrayView v = RealArray(joints, "joints", "acceleration");
        py::gil_scoped_release release;
        return MeanAccelerationMagnitude(v.tensor, fps);
      },
      py::arg("joints"), py::arg("fps") = 30.0, "HuMoR's Accel: mean ||a|| of the motion itself (m/s^2).");
  m.def(
      "foot_skating",
      [](const py::handle& joints, const py::handle& contact_joints, double fps, double height_margin,
         double max_vertical_speed) {
        const ArrayView v = RealArray(joints, "joints", "foot skating");
        const ArrayView c =
            RealArray(contact_joints.is_none() ? joints : contact_joints, "contact_joints", "foot skating");
        FootSkating s;
        {
          py::gil_scoped_release release;
          s = MeasureFootSkating(v.tensor, c.tensor, fps, ContactOptions(height_margin, max_vertical_speed));
        }
        py::dict d;
        d["mean_speed_m_s"] = s.mean_speed_m_s;
        d["contact_steps"] = s.contact_steps;
        return d;
      },
      py::arg("joints"), py::arg("contact_joints") = py::none(), py::arg("fps") = 30.0,
      py::arg("height_margin") = FootContactOptions().height_margin,
      py::arg("max_vertical_speed") = FootContactOptions().max_vertical_speed,
      "Horizontal foot speed (m/s) over the steps where the feet of `contact_joints` (the ground\n"
      "truth; default: `joints` itself) are on the ground: {'mean_speed_m_s', 'contact_steps'}.");
  m.def(
      "score_motion",
      [](const py::handle& pred, const py::handle& gt, double fps, const py::handle& pred_vertices,
         const py::handle& gt_vertices, double runtime_s) {
        const ArrayView p = RealArray(pred, "pred", "score"), g = RealArray(gt, "gt", "score");
        std::optional<ArrayView> pv, gv;
        if (!pred_vertices.is_none() && !gt_vertices.is_none()) {
          pv = RealArray(pred_vertices, "pred_vertices", "score");
          gv = RealArray(gt_vertices, "gt_vertices", "score");
        }
        MotionMetrics s;
        {
          py::gil_scoped_release release;
          s = ScoreMotion({p.tensor, pv ? pv->tensor : torch::Tensor()},
                          {g.tensor, gv ? gv->tensor : torch::Tensor()}, fps, FootContactOptions(), runtime_s);
        }
        py::dict d;
        d["frames"] = s.frames;
        d["mpjpe_mm"] = s.mpjpe_mm;
        d["pa_mpjpe_mm"] = s.pa_mpjpe_mm;
        d["v2v_mm"] = s.v2v_mm;
        d["accel_error_m_s2"] = s.accel_error_m_s2;
        d["accel_error_mm_frame2"] = s.accel_error_mm_frame2;
        d["accel_m_s2"] = s.accel_m_s2;
        d["skate_m_s"] = s.skate_m_s;
        d["runtime_ms_per_frame"] = s.runtime_ms_per_frame;
        return d;
      },
      py::arg("pred"), py::arg("gt"), py::arg("fps") = 30.0, py::arg("pred_vertices") = py::none(),
      py::arg("gt_vertices") = py::none(), py::arg("runtime_s") = NAN,
      "Every metric of `mdvae evaluate` for one prediction (eval/motion_metrics.h; NaN where one\n"
      "does not apply, e.g. v2v_mm without vertices); foot contacts from the ground truth.");
}

}  // namespace mdvae::python
