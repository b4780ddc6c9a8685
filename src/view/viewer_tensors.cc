#include "view/viewer_tensors.h"

#include "common/error.h"
#include "geometry/shape_string.h"
#include "kernels/joint_names.h"

namespace mdvae {
namespace {
std::vector<float> ContiguousFloats(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kCPU, torch::kFloat32).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}
}  // namespace

ViewerSequence MakeViewerSequence(const std::string& label, const torch::Tensor& joints,
                                  const torch::Tensor& noise_variance, const std::string& color) {
  if (!joints.defined() || joints.dim() != 3 || joints.size(0) < 1 || joints.size(1) != kNumBodyJoints ||
      joints.size(2) != 3 || !torch::isFloatingType(joints.scalar_type())) {
    throw MakeError(label, "joints have shape ", ShapeString(joints), ", expected [N,22,3] floating point");
  }
  ViewerSequence s;
  s.label = label;
  s.color = color;
  s.num_frames = joints.size(0);
  s.joints = ContiguousFloats(joints);
  if (noise_variance.defined()) {
    if (noise_variance.dim() != 2 || noise_variance.size(0) != s.num_frames ||
        noise_variance.size(1) != kNumBodyJoints || !torch::isFloatingType(noise_variance.scalar_type())) {
      throw MakeError(label, "noise_variance has shape ", ShapeString(noise_variance), ", expected [", s.num_frames,
                      ",22] floating point");
    }
    s.noise_variance = ContiguousFloats(noise_variance);
  }
  return s;
}

}  // namespace mdvae
