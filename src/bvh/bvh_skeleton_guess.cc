#include "bvh/bvh_skeleton_guess.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <vector>

#include "bvh/bvh_forward_kinematics.h"

namespace mdvae {
namespace {

constexpr int kMaxSampledFrames = 64;
constexpr double kTypicalHeightMetres = 1.7;

// Joint positions at up to kMaxSampledFrames frames spread over the take (the
// rest pose for a clip without frames).
std::vector<Eigen::Matrix3Xd> SampledPositions(const BvhClip& clip) {
  std::vector<Eigen::Matrix3Xd> out;
  const int n = clip.num_frames();
  if (n == 0) {
    out.push_back(BvhRestPose(clip).positions);
    return out;
  }
  const int samples = std::min(n, kMaxSampledFrames);
  for (int s = 0; s < samples; ++s) {
    const int f = samples == 1 ? 0 : static_cast<int>(static_cast<long long>(s) * (n - 1) / (samples - 1));
    out.push_back(BvhPoseAtFrame(clip, f).positions);
  }
  return out;
}

// Mean per-axis extent of the joints, the root left out: some rigs (Bandai's
// joint_Root) keep the root on the floor at the origin while the body walks
// metres away, which would make a horizontal axis look tallest.
Eigen::Vector3d MeanExtent(const std::vector<Eigen::Matrix3Xd>& frames) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Matrix3Xd& all : frames) {
    const Eigen::Index first = all.cols() > 1 ? 1 : 0;
    const auto p = all.rightCols(all.cols() - first);
    if (p.cols() > 0) sum += p.rowwise().maxCoeff() - p.rowwise().minCoeff();
  }
  return sum / static_cast<double>(std::max<size_t>(1, frames.size()));
}

int HeadJoint(const BvhClip& clip) {
  for (int j = 0; j < clip.num_joints(); ++j) {
    std::string lower = clip.joints[j].name;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (lower.find("head") != std::string::npos && !clip.joints[j].end_site) return j;
  }
  return -1;
}

BvhUpAxisGuess UpAxisFrom(const BvhClip& clip, const std::vector<Eigen::Matrix3Xd>& frames) {
  BvhUpAxisGuess guess;
  MeanExtent(frames).maxCoeff(&guess.axis);
  const int head = HeadJoint(clip);
  if (head > 0) {
    double above = 0.0;
    for (const Eigen::Matrix3Xd& p : frames) above += p(guess.axis, head) - p(guess.axis, 0);
    guess.sign = above < 0.0 ? -1 : 1;
  }
  return guess;
}

}  // namespace

const char* BvhUnitName(BvhUnit unit) {
  switch (unit) {
    case BvhUnit::kMetres: return "m";
    case BvhUnit::kCentimetres: return "cm";
    case BvhUnit::kMillimetres: return "mm";
    case BvhUnit::kCmuUnits: return "cmu";
    case BvhUnit::kUnknown: return "unknown";
  }
  return "unknown";
}

BvhUpAxisGuess GuessBvhUpAxis(const BvhClip& clip) { return UpAxisFrom(clip, SampledPositions(clip)); }

BvhUnitGuess GuessBvhUnitFromHeight(double height) {
  struct Candidate { BvhUnit unit; double metres; };
  static const Candidate kCandidates[] = {{BvhUnit::kMetres, 1.0},
                                          {BvhUnit::kCentimetres, 0.01},
                                          {BvhUnit::kMillimetres, 0.001},
                                          {BvhUnit::kCmuUnits, kCmuUnitInMetres}};
  BvhUnitGuess guess;
  guess.height = height;
  if (!(height > 0.0) || !std::isfinite(height)) return guess;  // kUnknown, scale 1
  double best = 1e300;
  for (const Candidate& c : kCandidates) {
    const double miss = std::abs(std::log(height * c.metres / kTypicalHeightMetres));
    if (miss < best) {
      best = miss;
      guess.unit = c.unit;
      guess.metres_per_unit = c.metres;
    }
  }
  if (best > std::log(2.0)) {
    guess.unit = BvhUnit::kUnknown;
    guess.metres_per_unit = kTypicalHeightMetres / height;
  }
  return guess;
}

BvhUnitGuess GuessBvhUnit(const BvhClip& clip) {
  const std::vector<Eigen::Matrix3Xd> frames = SampledPositions(clip);
  const BvhUpAxisGuess up = UpAxisFrom(clip, frames);
  return GuessBvhUnitFromHeight(MeanExtent(frames)[up.axis]);
}

}  // namespace mdvae
