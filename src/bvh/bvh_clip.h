// BvhClip: a BVH motion capture take held in memory, any hierarchy.
// Joints are stored in file (pre-order) order, so a joint's parent always
// comes before it; End Sites are joints too (end_site = true, no channels,
// named "<parent>_End"). frames holds one row per frame and one column per
// channel, columns in joint order then in each joint's listed channel order.
// Angles in the frames are degrees, lengths in the file's own unit.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace mdvae {

enum class BvhChannel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

// "Xposition", ..., "Zrotation" (the spelling used in files).
const char* BvhChannelName(BvhChannel c);
// Parses a channel name (case-sensitive, as files spell it); false if unknown.
bool ParseBvhChannelName(const std::string& name, BvhChannel* out);
inline bool IsPositionChannel(BvhChannel c) { return static_cast<int>(c) < 3; }
// Axis 0/1/2 (x/y/z) that the channel translates along or rotates about.
inline int BvhChannelAxis(BvhChannel c) { return static_cast<int>(c) % 3; }

struct BvhJoint {
  std::string name;
  int parent = -1;                               // index into BvhClip::joints; -1 for the root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // from the parent, in the parent's frame
  std::vector<BvhChannel> channels;
  bool end_site = false;
};

struct BvhClip {
  std::vector<BvhJoint> joints;
  double frame_time = 0.0;  // seconds
  Eigen::MatrixXd frames;   // [N, num_channels()]

  int num_frames() const { return static_cast<int>(frames.rows()); }
  double fps() const { return frame_time > 0.0 ? 1.0 / frame_time : 0.0; }
  // fps() rounded to the nearest integer when it is within 0.1% of it (files
  // store 1/30 as 0.0333333, so fps() is 30.00003); fps() otherwise.
  double nominal_fps() const;
  int num_joints() const { return static_cast<int>(joints.size()); }
  // Total channels over all joints (= frames.cols() in a valid clip).
  int num_channels() const;
  // Column of joint j's first channel in `frames`, for every joint.
  std::vector<int> ChannelStarts() const;
  // Index of the joint called `name`, or -1 if there is none.
  int JointIndex(const std::string& name) const;
  // "Hips Xrotation": the name of column `column` of `frames`, for messages.
  std::string ChannelLabel(int column) const;
};

}  // namespace mdvae
