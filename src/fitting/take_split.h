// Deterministic train / val / test assignment of mocap takes, by GROUP so that
// near-duplicate takes (one performer, content and style; one CMU session)
// never straddle the splits.
#pragma once

#include <cstdint>
#include <string>

namespace mdvae {

enum class DatasetSplit { kTrain, kVal, kTest };
const char* DatasetSplitName(DatasetSplit split);  // "train", "val", "test"

// Bandai "dataset-<k>_<content>_<style>_<id>.bvh" -> "dataset-<k>_<content>_<style>";
// any other file -> "<parent folder>/<stem without a trailing _<digits>>"
// (".../cmu/131_02.bvh" -> "cmu/131").
std::string TakeGroup(const std::string& path);

// 64-bit FNV-1a of the bytes.
uint64_t Fnv1a64(const std::string& text);

// FNV-1a(group) mod 10: 0-7 train, 8 val, 9 test (80/10/10).
DatasetSplit SplitForGroup(const std::string& group);

}  // namespace mdvae
