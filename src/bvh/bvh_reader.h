// Reading BVH files: any hierarchy (one ROOT), 0-6 channels per joint in any
// order, End Sites (named "<parent>_End"), CRLF / tabs / extra whitespace.
// A hand-written tokenizer over the whole file buffer (std::from_chars), so
// that the whole mocap corpus parses in about a second.
//
// Bad input throws mdvae::Error "<path>: line L: <problem>": no HIERARCHY,
// several ROOTs, unknown channel names, duplicate joint names, a truncated
// hierarchy, 0 frames, a Frames: count that disagrees with the numbers that
// follow, NaN/inf values ("NaN in frame 12, channel 'Hips Xrotation'"; frames
// counted from 0, as rows of BvhClip::frames), Frame Time <= 0 or non-finite.
#pragma once

#include <string>

#include "bvh/bvh_clip.h"

namespace mdvae {

BvhClip ReadBvh(const std::string& path);
// Parses BVH text already in memory; `where` names it in error messages.
BvhClip ParseBvh(const std::string& text, const std::string& where);

}  // namespace mdvae
