// mdvae.StreamingDenoiser: live denoising frame by frame (runtime/streaming_denoiser.h), for a
// capture script that cleans motion as it arrives. The model is read by the LibTorch-free
// runtime (runtime/runtime_model.h), as `mdvae stream` reads it; each push takes one frame's
// joints and returns the frames now due, each a dict of numpy arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "common/error.h"
#include "runtime/body_arrays.h"
#include "runtime/runtime_model.h"
#include "runtime/streaming_denoiser.h"
#include "smpl/default_body.h"

namespace mdvae::python {
namespace {

namespace py = pybind11;

constexpr int64_t kJoints = 22;

py::array_t<double> Copy(const std::vector<double>& v, std::vector<py::ssize_t> shape) {
  py::array_t<double> out(shape);
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

py::list FramesList(const std::vector<StreamedFrame>& frames) {
  py::list out;
  for (const StreamedFrame& f : frames) {
    py::dict d;
    d["index"] = f.index;
    d["joints"] = Copy(f.joints, {kJoints, 3});
    d["decoded_joints"] = Copy(f.decoded_joints, {kJoints, 3});
    d["noise_variance"] = Copy(f.noise_variance, {kJoints});
    out.append(std::move(d));
  }
  return out;
}

class Streamer {
 public:
  Streamer(const std::string& model_dir, const std::string& body, const StreamingDenoiserOptions& options)
      : model_(LoadRuntimeModel(model_dir)), body_(ReadBodyArrays(ResolveBodyPath(body))),
        stream_(std::make_unique<StreamingDenoiser>(model_, body_, options)) {}

  // One frame: joints [22,3] (or 66 numbers; NaN = missing), mask [22] or None.
  py::list Push(const py::handle& joints, const py::handle& mask) {
    const auto j = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(joints);
    if (!j || j.size() != kJoints * 3) {
      throw MakeError("push", "joints must be 22 x 3 numbers, got ", j ? std::to_string(j.size()) : "no array");
    }
    std::vector<char> m;
    if (!mask.is_none()) {
      const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(mask);
      if (!a || a.size() != kJoints) {
        throw MakeError("push", "mask must be 22 values, got ", a ? std::to_string(a.size()) : "no array");
      }
      for (py::ssize_t k = 0; k < kJoints; ++k) m.push_back(a.data()[k] != 0);
    }
    std::vector<StreamedFrame> due;
    {
      py::gil_scoped_release release;
      due = stream_->Push(j.data(), m.empty() ? nullptr : m.data());
    }
    return FramesList(due);
  }
  py::list PushDropped() {
    std::vector<StreamedFrame> due;
    {
      py::gil_scoped_release release;
      due = stream_->PushDropped();
    }
    return FramesList(due);
  }
  py::list Finish() {
    std::vector<StreamedFrame> due;
    {
      py::gil_scoped_release release;
      due = stream_->Finish();
    }
    return FramesList(due);
  }
  int64_t frames_pushed() const { return stream_->frames_pushed(); }

 private:
  RuntimeModel model_;
  BodyArrays body_;
  std::unique_ptr<StreamingDenoiser> stream_;  // reads model_ and body_
};

}  // namespace

void BindStreamingDenoiser(py::module_& m) {
  py::class_<Streamer>(m, "StreamingDenoiser",
                       "Live denoising: push one frame, get the denoised frame `lookahead` frames later.")
      .def(py::init([](const std::string& model_dir, const std::optional<std::string>& body, int64_t lookahead,
                       int64_t hop, int64_t context, double fps, const std::optional<std::vector<double>>& betas,
                       bool half_precision) {
             StreamingDenoiserOptions o;
             o.lookahead = lookahead;
             o.hop = hop;
             o.context = context;
             o.fps = fps;
             if (betas) o.betas = *betas;
             o.half_precision_weights = half_precision;
             py::gil_scoped_release release;  // reading the weights takes a while
             return new Streamer(model_dir, body.value_or(""), o);
           }),
           py::arg("model_dir"), py::arg("body") = py::none(), py::arg("lookahead") = 3, py::arg("hop") = 1,
           py::arg("context") = 21, py::arg("fps") = 30.0, py::arg("betas") = py::none(),
           py::arg("half_precision") = true,
           "Loads MODEL_DIR and the body (as mdvae.Denoiser). The rest as `mdvae stream`'s flags:\n"
           "lookahead L (frame t is returned once frame t+L has been pushed), hop (frames returned\n"
           "together), context (frames at 30 Hz each push denoises; 0: the model's window), fps (the\n"
           "capture's rate), betas (the performer's shape; default: fitted to the first frames),\n"
           "half_precision (the per-step products on half-precision weights).")
      .def("push", &Streamer::Push, py::arg("joints"), py::arg("mask") = py::none(),
           "One captured frame: joints [22,3] metres (NaN = missing), mask [22] (nonzero = observed).\n"
           "Returns the frames now due, oldest first: dicts of index (int), joints and\n"
           "decoded_joints [22,3], noise_variance [22] (m^2).")
      .def("push_dropped", &Streamer::PushDropped, "A frame that never arrived (every joint missing).")
      .def("finish", &Streamer::Finish,
           "The frames still held back by the look-ahead; the stream then starts again at frame 0.")
      .def_property_readonly("frames_pushed", &Streamer::frames_pushed);
}

}  // namespace mdvae::python
