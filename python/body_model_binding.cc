// mdvae.BodyModel: the SMPL-family forward pass (smpl/body_model.h), float64, for users who
// pose the denoiser's output (poses/trans/betas) or their own parameters.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>

#include "bindings.h"
#include "numpy_tensor.h"
#include "smpl/body_model.h"
#include "smpl/default_body.h"

namespace mdvae::python {
namespace {

class Body {
 public:
  // float64: the forward pass of a few frames costs little, and the joints then carry no
  // float32 rounding (the denoiser's own float32 body is within 1e-6 m of them).
  explicit Body(const std::string& path)
      : path_(ResolveBodyPath(path)), body_(BodyModel::Load(path_, torch::kFloat64)) {}

  py::dict Forward(const py::handle& poses, const py::handle& betas, const py::handle& trans,
                   bool vertices) const {
    const ArrayView pose_view = RealArray(poses, "poses", path_);
    std::optional<ArrayView> betas_view, trans_view;
    if (!betas.is_none()) betas_view = RealArray(betas, "betas", path_);
    if (!trans.is_none()) trans_view = RealArray(trans, "trans", path_);
    BodyModel::Output out;
    {
      py::gil_scoped_release release;
      out = body_.Forward(pose_view.tensor, betas_view ? betas_view->tensor : torch::Tensor(),
                          trans_view ? trans_view->tensor : torch::Tensor(), /*with_vertices=*/vertices);
    }
    py::dict d;
    d["joints"] = ToNumpy(out.joints);
    if (vertices) d["vertices"] = ToNumpy(out.vertices);
    return d;
  }

  const std::string& path() const { return path_; }
  const BodyModel& model() const { return body_; }

 private:
  std::string path_;
  BodyModel body_;
};

}  // namespace

void BindBodyModel(py::module_& m) {
  py::class_<Body>(m, "BodyModel", "An SMPL-family body model .npz (smpl/body_model.h), evaluated in float64.")
      .def(py::init([](const std::optional<std::string>& path) {
             py::gil_scoped_release release;
             return new Body(path.value_or(""));
           }),
           py::arg("path") = py::none(),
           "Loads PATH (default: $MDVAE_BODY, else data/body/neutral.npz of the source tree).")
      .def("forward", &Body::Forward, py::arg("poses"), py::arg("betas") = py::none(),
           py::arg("trans") = py::none(), py::arg("vertices") = false,
           "poses [N,J,3] or [N,3J]: axis-angle of all J joints, root first (J = num_joints, e.g.\n"
           "[N,72] for SMPL: take a denoised [N,156] `poses`[:, :72]); betas [K] or [N,K], K <=\n"
           "num_betas (missing components 0; None: the mean shape); trans [N,3] metres or None.\n"
           "Returns {'joints': [N,J,3]} and, with vertices=True, 'vertices' [N,V,3] (metres).")
      .def("__repr__", [](const Body& b) { return "mdvae.BodyModel('" + b.path() + "')"; })
      .def_property_readonly("path", &Body::path)
      .def_property_readonly("num_joints", [](const Body& b) { return b.model().num_joints(); })
      .def_property_readonly("num_betas", [](const Body& b) { return b.model().num_betas(); })
      .def_property_readonly("num_vertices", [](const Body& b) { return b.model().num_vertices(); })
      .def_property_readonly("parents", [](const Body& b) { return b.model().parents(); });
}

}  // namespace mdvae::python
