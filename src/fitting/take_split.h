// Deterministic train / val / test assignment of mocap takes, by GROUP so that
// near-duplicate takes (one performer, content and style; one CMU session)
// never straddle the splits.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mdvae {

enum class DatasetSplit { kTrain, kVal, kTest };
const char* DatasetSplitName(DatasetSplit split);  // "train", "val", "test"

// Bandai "dataset-<k>_<content>_<style>_<id>.bvh" -> "dataset-<k>_<content>_<style>";
// any other file -> "<parent folder>/<stem without a trailing _<digits>>"
// (".../cmu/131_02.bvh" -> "cmu/131").
std::string TakeGroup(const std::string& path);

// The folder a take was imported from, as a short label for reports: the last two names of
// its parent folder ("/d/cmu-daz/atelier/05_01.bvh" -> "cmu-daz/atelier"; "x.bvh" -> ".").
// Takes of one folder share a studio and a rig, the unit a prior may generalise badly to.
std::string TakeFolderLabel(const std::string& path);

// 64-bit FNV-1a of the bytes.
uint64_t Fnv1a64(const std::string& text);

// FNV-1a(group) mod 10: 0-7 train, 8 val, 9 test (80/10/10).
DatasetSplit SplitForGroup(const std::string& group);

// Splits for many takes at once: SplitForGroup of each take's group, except that
// forced_test[i] puts take i in test, and within each folder of takes (a BVH's parent
// folder) that holds at least `min_groups_to_top_up` groups, a split that got no group
// from the hash receives one train group (the one with the smallest FNV-1a(group)), so
// that val and test each hold a whole subject or style that training never sees, for
// every source. paths and forced_test have one entry per take.
std::vector<DatasetSplit> AssignTakeSplits(const std::vector<std::string>& paths,
                                           const std::vector<bool>& forced_test,
                                           int min_groups_to_top_up = 5);

}  // namespace mdvae
