// `mdvae bvh-info TAKE.bvh`: what a BVH take holds, and the unit / up axis
// the importer would guess for it (heuristics; the importer takes overrides).
#include <cstdio>
#include <string>

#include "bvh/bvh_clip.h"
#include "bvh/bvh_reader.h"
#include "bvh/bvh_skeleton_guess.h"
#include "command.h"
#include "common/error.h"

namespace {

std::string ChannelList(const mdvae::BvhJoint& joint) {
  std::string out;
  for (mdvae::BvhChannel c : joint.channels) {
    if (!out.empty()) out += ' ';
    out += mdvae::BvhChannelName(c);
  }
  return out.empty() ? "-" : out;
}

}  // namespace

MDVAE_COMMAND(bvh_info, "bvh-info", "TAKE.bvh",
              "Print a BVH take's joints, channels, frames, rate, guessed unit and up axis") {
  if (args.size() != 1) throw mdvae::Error("mdvae bvh-info", "expected one argument, TAKE.bvh");
  const mdvae::BvhClip clip = mdvae::ReadBvh(args[0]);
  int end_sites = 0;
  for (const mdvae::BvhJoint& j : clip.joints) end_sites += j.end_site ? 1 : 0;
  const mdvae::BvhUnitGuess unit = mdvae::GuessBvhUnit(clip);
  const mdvae::BvhUpAxisGuess up = mdvae::GuessBvhUpAxis(clip);
  std::printf("file: %s\n", args[0].c_str());
  std::printf("frames: %d, fps: %g (Frame Time %g s), duration: %.3f s\n", clip.num_frames(),
              clip.nominal_fps(), clip.frame_time, clip.num_frames() * clip.frame_time);
  std::printf("joints: %d + %d End Sites, channels: %d\n", clip.num_joints() - end_sites, end_sites,
              clip.num_channels());
  std::printf("unit (guess): %s, 1 unit = %g m (skeleton height %.4g units = %.3f m)\n",
              mdvae::BvhUnitName(unit.unit), unit.metres_per_unit, unit.height,
              unit.height * unit.metres_per_unit);
  std::printf("up axis (guess): %c%c\n", up.sign > 0 ? '+' : '-', "xyz"[up.axis]);
  std::printf("%-4s %-24s %-24s %-32s %s\n", "#", "joint", "parent", "offset", "channels");
  for (int j = 0; j < clip.num_joints(); ++j) {
    const mdvae::BvhJoint& joint = clip.joints[j];
    const std::string parent = joint.parent < 0 ? "-" : clip.joints[joint.parent].name;
    char offset[96];
    std::snprintf(offset, sizeof(offset), "(%g, %g, %g)", joint.offset.x(), joint.offset.y(),
                  joint.offset.z());
    std::printf("%-4d %-24s %-24s %-32s %s\n", j, (joint.name + (joint.end_site ? " *" : "")).c_str(),
                parent.c_str(), offset, ChannelList(joint).c_str());
  }
  std::printf("(* End Site)\n");
  return 0;
}
