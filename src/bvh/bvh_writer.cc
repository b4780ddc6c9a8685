#include "bvh/bvh_writer.h"

#include <charconv>
#include <cmath>
#include <vector>

#include "common/atomic_file.h"
#include "common/error.h"

namespace mdvae {
namespace {

void AppendNumber(std::string* out, double v) {
  char buffer[32];
  if (v == 0.0) v = 0.0;  // "-0" reads back as 0 anyway; print it plainly
  const auto r = std::to_chars(buffer, buffer + sizeof(buffer), v);
  out->append(buffer, r.ptr);
}

class Serializer {
 public:
  Serializer(const BvhClip& clip, const std::string& where) : clip_(clip), where_(where) {}

  std::string Run() {
    Validate();
    out_ = "HIERARCHY\n";
    WriteJoint(root_, 0);
    WriteMotion();
    return std::move(out_);
  }

 private:
  void Validate() {
    const int J = clip_.num_joints();
    if (J == 0) throw Error(where_, "clip has no joints");
    children_.assign(J, {});
    root_ = -1;
    for (int j = 0; j < J; ++j) {
      const BvhJoint& joint = clip_.joints[j];
      if (joint.parent < 0) {
        if (root_ >= 0) {
          throw Error(where_, "several roots ('" + clip_.joints[root_].name + "', '" + joint.name +
                                  "'); BVH holds one skeleton");
        }
        root_ = j;
      } else if (joint.parent >= J || joint.parent == j) {
        throw MakeError(where_, "joint '", joint.name, "' has a bad parent index ", joint.parent);
      } else {
        children_[joint.parent].push_back(j);
      }
      if (joint.end_site && !joint.channels.empty()) {
        throw Error(where_, "End Site '" + joint.name + "' has channels");
      }
      if (joint.name.empty() && !joint.end_site) throw MakeError(where_, "joint ", j, " has no name");
      if (!joint.offset.allFinite()) throw Error(where_, "joint '" + joint.name + "' OFFSET is not finite");
    }
    if (root_ < 0) throw Error(where_, "clip has no root joint");
    if (clip_.joints[root_].end_site) throw Error(where_, "the root cannot be an End Site");
    for (int j = 0; j < J; ++j) {
      if (clip_.joints[j].end_site && !children_[j].empty()) {
        throw Error(where_, "End Site '" + clip_.joints[j].name + "' has children");
      }
    }
    // Depth-first order from the root; a joint not reached sits on a cycle.
    std::vector<int> stack{root_};
    while (!stack.empty()) {
      const int j = stack.back();
      stack.pop_back();
      order_.push_back(j);
      if (static_cast<int>(order_.size()) > J) break;
      for (auto it = children_[j].rbegin(); it != children_[j].rend(); ++it) stack.push_back(*it);
    }
    if (static_cast<int>(order_.size()) != J) throw Error(where_, "joint parents form a cycle");
    if (clip_.frames.cols() != clip_.num_channels()) {
      throw MakeError(where_, "frames have ", clip_.frames.cols(), " columns but the joints have ",
                      clip_.num_channels(), " channels");
    }
    if (clip_.num_frames() == 0) throw Error(where_, "clip has 0 frames");
    if (!std::isfinite(clip_.frame_time) || clip_.frame_time <= 0.0) {
      throw Error(where_, "frame_time must be positive and finite");
    }
    if (!clip_.frames.allFinite()) throw Error(where_, "frames contain NaN or inf");
  }

  void Indent(int depth) { out_.append(static_cast<size_t>(depth), '\t'); }

  void WriteJoint(int j, int depth) {
    const BvhJoint& joint = clip_.joints[j];
    Indent(depth);
    if (joint.end_site) {
      out_ += "End Site\n";
    } else {
      out_ += (joint.parent < 0 ? "ROOT " : "JOINT ") + joint.name + "\n";
    }
    Indent(depth);
    out_ += "{\n";
    Indent(depth + 1);
    out_ += "OFFSET";
    for (int k = 0; k < 3; ++k) {
      out_ += ' ';
      AppendNumber(&out_, joint.offset[k]);
    }
    out_ += '\n';
    if (!joint.end_site) {
      Indent(depth + 1);
      out_ += "CHANNELS " + std::to_string(joint.channels.size());
      for (BvhChannel c : joint.channels) {
        out_ += ' ';
        out_ += BvhChannelName(c);
      }
      out_ += '\n';
    }
    for (int child : children_[j]) WriteJoint(child, depth + 1);
    Indent(depth);
    out_ += "}\n";
  }

  void WriteMotion() {
    const std::vector<int> starts = clip_.ChannelStarts();
    std::vector<int> columns;  // file column -> clip column, in written joint order
    for (int j : order_) {
      for (size_t k = 0; k < clip_.joints[j].channels.size(); ++k) {
        columns.push_back(starts[j] + static_cast<int>(k));
      }
    }
    out_ += "MOTION\nFrames: " + std::to_string(clip_.num_frames()) + "\nFrame Time: ";
    AppendNumber(&out_, clip_.frame_time);
    out_ += '\n';
    out_.reserve(out_.size() + static_cast<size_t>(clip_.frames.size()) * 12);
    for (int f = 0; f < clip_.num_frames(); ++f) {
      for (size_t k = 0; k < columns.size(); ++k) {
        if (k > 0) out_ += ' ';
        AppendNumber(&out_, clip_.frames(f, columns[k]));
      }
      out_ += '\n';
    }
  }

  const BvhClip& clip_;
  const std::string& where_;
  std::string out_;
  std::vector<std::vector<int>> children_;
  std::vector<int> order_;
  int root_ = -1;
};

}  // namespace

std::string SerializeBvh(const BvhClip& clip, const std::string& where) {
  return Serializer(clip, where).Run();
}

void WriteBvh(const std::string& path, const BvhClip& clip) {
  WriteFileAtomically(path, SerializeBvh(clip, path));
}

}  // namespace mdvae
