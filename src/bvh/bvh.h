// The bvh module in one include: clip type, reader, writer, forward
// kinematics and the unit / up-axis heuristics.
#pragma once

#include "bvh/bvh_clip.h"
#include "bvh/bvh_forward_kinematics.h"
#include "bvh/bvh_reader.h"
#include "bvh/bvh_skeleton_guess.h"
#include "bvh/bvh_writer.h"
