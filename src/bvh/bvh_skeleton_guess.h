// Heuristic guesses of a BVH take's length unit and up axis, for importers
// that are not told them. HEURISTICS: they assume a roughly standing adult
// (1.2-2.2 m tall) and can be wrong for crawling, lying or non-human rigs, so
// every caller must let the user override them (the BVH importer does).
//
// Both look at posed frames (up to 64 spread over the take), not only the rest
// pose: rigs like Bandai's store bones along +x in the rest pose and stand up
// only through their rotation channels, so the rest pose is "tallest" along x.
#pragma once

#include <string>

#include "bvh/bvh_clip.h"

namespace mdvae {

enum class BvhUnit { kMetres, kCentimetres, kMillimetres, kCmuUnits, kUnknown };
const char* BvhUnitName(BvhUnit unit);  // "m", "cm", "mm", "cmu", "unknown"

// One CMU length unit in metres (CMU FAQ: multiply by 0.056444).
constexpr double kCmuUnitInMetres = 0.056444;

struct BvhUnitGuess {
  BvhUnit unit = BvhUnit::kUnknown;
  double metres_per_unit = 1.0;  // for kUnknown: scales the skeleton to 1.7 m
  double height = 0.0;           // skeleton height in the file's units
};

struct BvhUpAxisGuess {
  int axis = 1;  // 0 = x, 1 = y, 2 = z
  int sign = 1;  // +1 if up is +axis
};

// The axis along which the posed skeleton is tallest (mean extent over the
// sampled frames); the sign puts a joint named "head" (any case) above the
// root, +1 when there is no such joint.
BvhUpAxisGuess GuessBvhUpAxis(const BvhClip& clip);

// Extents leave the root joint out (see the .cc).
// Height = mean extent along the guessed up axis; the unit is the one among
// m / cm / mm / CMU units that makes the height closest to 1.7 m (kUnknown if
// none is within a factor 2 of it).
BvhUnitGuess GuessBvhUnit(const BvhClip& clip);
BvhUnitGuess GuessBvhUnitFromHeight(double height);

}  // namespace mdvae
