// Writing BVH files. Numbers are printed in the shortest form that reads back
// to the same double (std::to_chars), so write -> read is exact; End Site
// names are not stored by the format (ReadBvh names them "<parent>_End").
// Joints are written depth-first from the root; the frame columns follow.
#pragma once

#include <string>

#include "bvh/bvh_clip.h"

namespace mdvae {

// Throws mdvae::Error("<path>: ...") for an inconsistent clip (not one root,
// a parent after its child, channels on an End Site, children under an End
// Site, frames.cols() != num_channels(), frame_time <= 0) or a failed write.
// Atomic: a temporary file renamed into place.
void WriteBvh(const std::string& path, const BvhClip& clip);
// The BVH text WriteBvh writes; `where` names the clip in error messages.
std::string SerializeBvh(const BvhClip& clip, const std::string& where);

}  // namespace mdvae
