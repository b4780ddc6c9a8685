#include "bvh/bvh_clip.h"

#include <cmath>

namespace mdvae {

const char* BvhChannelName(BvhChannel c) {
  switch (c) {
    case BvhChannel::kXposition: return "Xposition";
    case BvhChannel::kYposition: return "Yposition";
    case BvhChannel::kZposition: return "Zposition";
    case BvhChannel::kXrotation: return "Xrotation";
    case BvhChannel::kYrotation: return "Yrotation";
    case BvhChannel::kZrotation: return "Zrotation";
  }
  return "?";
}

bool ParseBvhChannelName(const std::string& name, BvhChannel* out) {
  static const BvhChannel kAll[] = {BvhChannel::kXposition, BvhChannel::kYposition,
                                    BvhChannel::kZposition, BvhChannel::kXrotation,
                                    BvhChannel::kYrotation, BvhChannel::kZrotation};
  for (BvhChannel c : kAll) {
    if (name == BvhChannelName(c)) {
      *out = c;
      return true;
    }
  }
  return false;
}

double BvhClip::nominal_fps() const {
  const double f = fps();
  const double rounded = std::round(f);
  if (rounded > 0.0 && std::abs(f - rounded) <= 1e-3 * rounded) return rounded;
  return f;
}

int BvhClip::num_channels() const {
  int n = 0;
  for (const BvhJoint& j : joints) n += static_cast<int>(j.channels.size());
  return n;
}

std::vector<int> BvhClip::ChannelStarts() const {
  std::vector<int> starts(joints.size());
  int column = 0;
  for (size_t j = 0; j < joints.size(); ++j) {
    starts[j] = column;
    column += static_cast<int>(joints[j].channels.size());
  }
  return starts;
}

int BvhClip::JointIndex(const std::string& name) const {
  for (size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].name == name) return static_cast<int>(j);
  }
  return -1;
}

std::string BvhClip::ChannelLabel(int column) const {
  int start = 0;
  for (const BvhJoint& j : joints) {
    const int n = static_cast<int>(j.channels.size());
    if (column < start + n) return j.name + " " + BvhChannelName(j.channels[column - start]);
    start += n;
  }
  return "column " + std::to_string(column);
}

}  // namespace mdvae
