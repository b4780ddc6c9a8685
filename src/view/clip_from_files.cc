#include "view/clip_from_files.h"

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>

#include "common/error.h"
#include "geometry/rotations.h"
#include "geometry/shape_string.h"
#include "io/npz.h"
#include "io_torch/npy_tensor.h"
#include "motion/motion_sequence.h"
#include "smpl/body_model.h"
#include "smpl/default_body.h"
#include "kernels/joint_names.h"

namespace mdvae {
namespace {

constexpr char kGroundTruthColor[] = "#e9ecef";  // near white: the ground truth stands apart

// The project's one shape string (geometry/shape_string.h) for an array as read: a meta tensor
// has the shape and no data.
std::string ShapeText(const std::vector<int64_t>& shape) {
  return ShapeString(torch::empty(shape, torch::TensorOptions().device(torch::kMeta)));
}

// `key` as [N,22,3] floats (N from the array, or checked against `frames` when >= 0).
std::vector<float> JointArray(const Npz& npz, const std::string& key, const std::string& path, int64_t frames) {
  const NpyArray& a = npz.Numeric(key);
  if (a.shape.size() != 3 || a.shape[1] != kNumBodyJoints || a.shape[2] != 3 || a.shape[0] < 1 ||
      (frames >= 0 && a.shape[0] != frames)) {
    throw MakeError(path, "'", key, "' has shape ", ShapeText(a.shape), ", expected [",
                    frames >= 0 ? std::to_string(frames) : std::string("N"), ",22,3]");
  }
  std::vector<float> v = a.ToFloats(path + ": '" + key + "'");
  bool any_finite = false;
  for (float x : v) any_finite = any_finite || std::isfinite(x);
  if (!any_finite) throw MakeError(path, "'", key, "' holds no finite value");
  return v;
}

std::vector<float> PerJointArray(const Npz& npz, const std::string& key, const std::string& path, int64_t frames) {
  const NpyArray& a = npz.Numeric(key);
  if (a.shape != std::vector<int64_t>{frames, kNumBodyJoints}) {
    throw MakeError(path, "'", key, "' has shape ", ShapeText(a.shape), ", expected [", frames, ",22]");
  }
  return a.ToFloats(path + ": '" + key + "'");
}

std::optional<double> FrameRate(const Npz& npz, const std::string& path) {
  for (const char* key : {"fps", "mocap_framerate", "mocap_frame_rate"}) {
    if (npz.Has(key)) {
      const double fps = npz.Numeric(key).ScalarAsDouble(path + ": '" + key + "'");
      if (!(fps > 0) || !std::isfinite(fps)) throw MakeError(path, "'", key, "' is ", fps, ", expected > 0");
      return fps;
    }
  }
  return std::nullopt;
}

// An observation's ground-truth parameters (gt_poses [N,72|156], gt_trans, gt_betas).
MotionSequence GroundTruthMotion(const Npz& npz, const std::string& path, int64_t frames) {
  const torch::Tensor poses = npz.Tensor("gt_poses").to(torch::kFloat64);
  const torch::Tensor trans = npz.Tensor("gt_trans").to(torch::kFloat64);
  if (poses.dim() != 2 || poses.size(0) != frames || poses.size(1) < 66 || trans.dim() != 2 ||
      trans.size(0) != frames || trans.size(1) != 3) {
    throw MakeError(path, "'gt_poses'/'gt_trans' have shapes ", ShapeString(poses), "/", ShapeString(trans),
                    ", expected [", frames, ",72|156]/[", frames, ",3]");
  }
  MotionSequence seq;
  seq.root_orient = poses.narrow(1, 0, 3);
  seq.pose_body = poses.narrow(1, 3, 63);
  seq.trans = trans;
  seq.betas = npz.Has("gt_betas") ? npz.Tensor("gt_betas").to(torch::kFloat64).reshape({-1})
                                  : torch::zeros({0}, torch::kFloat64);
  seq.fps = 30.0;
  ValidateSequence(seq, path);
  return seq;
}

// The body model, read on first use (only takes without joints and meshes need it).
class LazyBody {
 public:
  explicit LazyBody(std::string path) : path_(std::move(path)) {}
  const BodyModelData& data() {
    Load();
    return *data_;
  }
  const BodyModel& model() {
    Load();
    return *model_;
  }
  // Betas cut to the model's count (a 16-beta file on a 10-beta body keeps its first 10).
  torch::Tensor Betas(const MotionSequence& seq) {
    const int64_t k = std::min<int64_t>(seq.betas.numel(), model().num_betas());
    return seq.betas.reshape({-1}).narrow(0, 0, k).to(torch::kFloat64);
  }

 private:
  void Load() {
    if (model_) return;
    const std::string path = ResolveBodyPath(path_);
    data_ = std::make_unique<BodyModelData>(LoadBodyModelData(path));
    model_ = std::make_unique<BodyModel>(*data_, torch::kFloat64);
  }
  std::string path_;
  std::unique_ptr<BodyModelData> data_;
  std::unique_ptr<BodyModel> model_;
};

std::vector<float> FloatsOf(const torch::Tensor& t) {
  const torch::Tensor c = t.to(torch::kFloat32).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

std::vector<float> ForwardKinematicsJoints(const MotionSequence& seq, LazyBody& body) {
  const BodyModel& model = body.model();
  const torch::Tensor pose = BodyPose(seq, model.num_joints());
  const torch::Tensor joints = model.Forward(pose, body.Betas(seq), seq.trans, /*with_vertices=*/false).joints;
  return FloatsOf(joints.narrow(1, 0, kNumBodyJoints));
}

ViewerMesh MeshOf(const MotionSequence& seq, LazyBody& body, int64_t sequence_index) {
  const BodyModelData& data = body.data();
  const BodyModel& model = body.model();
  const torch::Tensor betas = body.Betas(seq);
  const int64_t k = betas.numel(), v = data.num_vertices(), j = data.num_joints();
  ViewerMesh mesh;
  mesh.sequence = sequence_index;
  torch::Tensor rest = data.v_template.to(torch::kFloat64);
  if (k > 0) rest = rest + torch::matmul(data.shapedirs.narrow(2, 0, k).to(torch::kFloat64), betas);
  mesh.rest_vertices = FloatsOf(rest);
  const torch::Tensor faces = data.faces.to(torch::kInt64).contiguous();
  mesh.faces.assign(faces.data_ptr<int64_t>(), faces.data_ptr<int64_t>() + faces.numel());
  // The 4 largest weights per vertex: three.js skins with 4 (the open body uses at most 3).
  const auto [weights, joints] = torch::topk(data.weights.to(torch::kFloat64), std::min<int64_t>(4, j), 1);
  torch::Tensor w = weights / weights.sum(1, true).clamp_min(1e-12);
  torch::Tensor idx = joints;
  if (j < 4) {
    w = torch::cat({w, torch::zeros({v, 4 - j}, w.options())}, 1);
    idx = torch::cat({idx, torch::zeros({v, 4 - j}, idx.options())}, 1);
  }
  mesh.skin_weights = FloatsOf(w);
  const torch::Tensor idx8 = idx.to(torch::kUInt8).contiguous();
  mesh.skin_joints.assign(idx8.data_ptr<uint8_t>(), idx8.data_ptr<uint8_t>() + idx8.numel());
  mesh.rest_joints = FloatsOf(model.RestJoints(betas.numel() > 0 ? betas : torch::Tensor()).squeeze(0));
  mesh.parents.assign(data.parents.begin(), data.parents.end());
  // Quaternions (w, x, y, z) of the axis-angles, stored (x, y, z, w) as three.js orders them.
  const torch::Tensor q = AxisAngleToQuaternion(BodyPose(seq, j));
  mesh.local_rotations = FloatsOf(torch::cat({q.narrow(-1, 1, 3), q.narrow(-1, 0, 1)}, -1));
  mesh.translations = FloatsOf(seq.trans);
  return mesh;
}

std::string Stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

// The file names less what every one of them starts with, cut back to a '.', '_' or '-' so that
// no label is empty or starts inside a word.
std::vector<std::string> DefaultLabels(const std::vector<std::string>& paths) {
  std::vector<std::string> stems;
  for (const std::string& p : paths) stems.push_back(Stem(p));
  if (stems.size() < 2) return stems;
  size_t common = stems[0].size();
  for (const std::string& s : stems) {
    size_t i = 0;
    while (i < common && i < s.size() && s[i] == stems[0][i]) ++i;
    common = i;
  }
  for (const std::string& s : stems) common = std::min(common, s.empty() ? size_t{0} : s.size() - 1);
  while (common > 0 && std::string("._-").find(stems[0][common - 1]) == std::string::npos) --common;
  for (std::string& s : stems) s = s.substr(common);
  return stems;
}

struct SourcedSequence {
  ViewerSequence sequence;
  std::string path;
  bool ground_truth = false;
  std::optional<MotionSequence> body;  // the parameters that drive it, where known
};

// A mesh plays the joints' frames: its parameters must have as many.
void CheckBodyFrames(const std::string& path, const MotionSequence& seq, int64_t frames) {
  if (seq.num_frames() != frames) {
    throw MakeError(path, "body parameters have ", seq.num_frames(), " frames, the joints ", frames);
  }
}

void ReadFile(const std::string& path, const std::string& label, bool with_body, LazyBody& body,
              std::vector<SourcedSequence>* out, std::optional<double>* fps) {
  if (!std::filesystem::is_regular_file(path)) throw Error(path, "no such file");
  const Npz npz = ReadNpz(path);
  *fps = FrameRate(npz, path);
  const bool has_pose_keys = (npz.Has("poses") || npz.Has("root_orient")) && npz.Has("trans");
  if (!npz.Has("joints")) {
    if (!has_pose_keys) throw Error(path, "holds no 'joints' [N,22,3] (nor 'poses' and 'trans') to show");
    SourcedSequence s;
    s.path = path;
    s.body = ReadAmass(path);
    s.sequence.label = label;
    s.sequence.num_frames = s.body->num_frames();
    s.sequence.joints = ForwardKinematicsJoints(*s.body, body);
    out->push_back(std::move(s));
    return;
  }
  SourcedSequence main;
  main.path = path;
  main.sequence.joints = JointArray(npz, "joints", path, -1);
  const int64_t frames = static_cast<int64_t>(main.sequence.joints.size()) / (kNumBodyJoints * 3);
  main.sequence.num_frames = frames;
  main.sequence.label = label;
  // A denoise output carries its observation's `mask` too, but its joints fill what the mask
  // hid: only an observation's joints are hidden by its mask.
  const bool denoise_output = npz.Has("noise_variance") || npz.Has("decoded_joints");
  const bool observation = !denoise_output && (npz.Has("mask") || npz.Has("gt_joints"));
  if (observation && npz.Has("mask")) {
    const std::vector<float> mask = PerJointArray(npz, "mask", path, frames);
    for (size_t i = 0; i < mask.size(); ++i) {
      if (mask[i] == 0)
        main.sequence.joints[i * 3] = main.sequence.joints[i * 3 + 1] = main.sequence.joints[i * 3 + 2] = NAN;
    }
    bool any_seen = false;
    for (float x : main.sequence.joints) any_seen = any_seen || std::isfinite(x);
    if (!any_seen) throw Error(path, "'mask' hides every joint");
  }
  if (npz.Has("noise_variance")) main.sequence.noise_variance = PerJointArray(npz, "noise_variance", path, frames);
  // Body parameters are read only for a mesh, so a file whose parameters are unusable still
  // shows its joints.
  if (with_body && !observation && has_pose_keys) {
    main.body = ReadAmass(path);
    CheckBodyFrames(path, *main.body, frames);
  }
  out->push_back(std::move(main));
  if (npz.Has("gt_joints")) {
    SourcedSequence gt;
    gt.path = path;
    gt.ground_truth = true;
    gt.sequence.label = "ground truth";
    gt.sequence.color = kGroundTruthColor;
    gt.sequence.joints = JointArray(npz, "gt_joints", path, frames);
    gt.sequence.num_frames = frames;
    if (with_body && npz.Has("gt_poses") && npz.Has("gt_trans")) gt.body = GroundTruthMotion(npz, path, frames);
    for (const SourcedSequence& s : *out) {
      if (s.ground_truth && s.sequence.joints == gt.sequence.joints) return;  // shown already
    }
    out->push_back(std::move(gt));
  }
}

int64_t ResolveReference(const std::vector<SourcedSequence>& seqs, const std::string& reference,
                         const std::string& where) {
  if (reference == "none") return -1;
  if (reference.empty()) {
    for (size_t i = 0; i < seqs.size(); ++i) {
      if (seqs[i].ground_truth) return static_cast<int64_t>(i);
    }
    return seqs.size() > 1 ? 0 : -1;
  }
  const bool is_index = reference.find_first_not_of("0123456789") == std::string::npos;
  if (is_index) {
    // At most 9 digits, so that stoll cannot overflow; no clip has that many sequences.
    if (reference.size() <= 9 && std::stoll(reference) < static_cast<int64_t>(seqs.size())) {
      return std::stoll(reference);
    }
    throw MakeError(where, reference, " is not a sequence index (there are ", seqs.size(), ")");
  }
  for (size_t i = 0; i < seqs.size(); ++i) {
    if (seqs[i].sequence.label == reference) return static_cast<int64_t>(i);
  }
  std::string labels;
  for (const SourcedSequence& s : seqs) labels += (labels.empty() ? "" : ", ") + s.sequence.label;
  throw MakeError(where, "no sequence is labelled '", reference, "' (sequences: ", labels, ")");
}

}  // namespace

ViewerClip ViewerClipFromFiles(const std::vector<std::string>& paths, const ClipFromFilesOptions& options) {
  if (paths.empty()) throw Error("view", "no input file given");
  if (!options.labels.empty() && options.labels.size() != paths.size()) {
    throw MakeError(options.labels_name, options.labels.size(), " label(s) for ", paths.size(), " input file(s)");
  }
  const std::vector<std::string> labels = options.labels.empty() ? DefaultLabels(paths) : options.labels;
  LazyBody body(options.body_path);
  std::vector<SourcedSequence> seqs;
  std::optional<double> fps;
  std::string fps_file;
  for (size_t i = 0; i < paths.size(); ++i) {
    std::optional<double> file_fps;
    ReadFile(paths[i], labels[i], options.mesh, body, &seqs, &file_fps);
    if (!file_fps || options.fps > 0) continue;
    if (fps && std::abs(*fps - *file_fps) > 1e-6) {
      throw MakeError(paths[i], *file_fps, " fps, but ", fps_file, " has ", *fps,
                      " fps (set the viewer's fps to play them frame by frame at one rate)");
    }
    if (!fps) fps_file = paths[i];
    fps = file_fps;
  }
  ViewerClip clip;
  clip.fps = options.fps > 0 ? options.fps : fps.value_or(30.0);
  clip.reference = ResolveReference(seqs, options.reference, options.reference_name);
  if (clip.reference >= 0) {
    const SourcedSequence& ref = seqs[clip.reference];
    for (const SourcedSequence& s : seqs) {
      if (s.sequence.num_frames != ref.sequence.num_frames) {
        throw MakeError(s.path, s.sequence.num_frames, " frames, but the reference '", ref.sequence.label, "' (",
                        ref.path, ") has ", ref.sequence.num_frames,
                        " (a per-frame error needs equal counts; reference 'none' shows them without)");
      }
    }
  }
  clip.name = !options.name.empty() ? options.name : Stem(seqs[std::max<int64_t>(clip.reference, 0)].path);
  if (options.mesh) {
    size_t with_body = 0;
    while (with_body < seqs.size() && !seqs[with_body].body) ++with_body;
    if (with_body == seqs.size()) {
      throw Error(paths[0],
                  "no input has body parameters (poses/trans/betas, or an observation's gt_poses) for a mesh");
    }
    clip.meshes.push_back(MeshOf(*seqs[with_body].body, body, static_cast<int64_t>(with_body)));
  }
  for (SourcedSequence& s : seqs) clip.sequences.push_back(std::move(s.sequence));
  return clip;
}

}  // namespace mdvae
