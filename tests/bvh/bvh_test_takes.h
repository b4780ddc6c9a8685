// Tiny hand-written BVH takes shared by the bvh tests.
#pragma once

#include <string>

namespace mdvae::testing {

// Hips (6 channels, root) -> Arm (OFFSET 1 0 0, ZXY rotations) -> End Site
// (OFFSET 0 2 0). Frame 0: root at (10, 20, 30) turned 90 degrees about z;
// frame 1: all zero. Line numbers: MOTION is line 16, frame 0 line 19,
// frame 1 line 20.
inline std::string TwoJointTake() {
  return "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "  OFFSET 0 0 0\n"
         "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
         "  JOINT Arm\n"
         "  {\n"
         "    OFFSET 1 0 0\n"
         "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
         "    End Site\n"
         "    {\n"
         "      OFFSET 0 2 0\n"
         "    }\n"
         "  }\n"
         "}\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.04\n"
         "10 20 30 90 0 0 0 0 0\n"
         "0 0 0 0 0 0 0 0 0\n";
}

// Replaces the first occurrence of `from` in `text` by `to` (must be there).
inline std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("test bug: '" + from + "' not in text");
  return text.replace(at, from.size(), to);
}

}  // namespace mdvae::testing
