#include "fitting/take_split.h"

#include <cctype>
#include <filesystem>
#include <map>
#include <set>

#include "common/error.h"

namespace mdvae {
namespace {

// "131_02" -> "131"; "walk" -> "walk"; "_07" -> "_07" (never empty).
std::string StripTrailingNumber(const std::string& stem) {
  size_t end = stem.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(stem[end - 1]))) --end;
  if (end < stem.size() && end > 1 && stem[end - 1] == '_') return stem.substr(0, end - 1);
  return stem;
}

bool IsBandaiStem(const std::string& stem) {
  if (stem.rfind("dataset-", 0) != 0) return false;
  size_t i = 8;
  if (i >= stem.size() || !std::isdigit(static_cast<unsigned char>(stem[i]))) return false;
  while (i < stem.size() && std::isdigit(static_cast<unsigned char>(stem[i]))) ++i;
  return i < stem.size() && stem[i] == '_';
}

}  // namespace

const char* DatasetSplitName(DatasetSplit split) {
  switch (split) {
    case DatasetSplit::kTrain: return "train";
    case DatasetSplit::kVal: return "val";
    case DatasetSplit::kTest: return "test";
  }
  return "train";
}

std::string TakeGroup(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string stem = p.stem().string();
  if (IsBandaiStem(stem)) return StripTrailingNumber(stem);
  const std::string parent = p.parent_path().filename().string();
  return (parent.empty() ? std::string() : parent + "/") + StripTrailingNumber(stem);
}

std::string TakeFolderLabel(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const std::filesystem::path above = parent.parent_path().filename();
  const std::string label = above.empty() ? parent.filename().string() : (above / parent.filename()).string();
  return label.empty() ? "." : label;
}

uint64_t Fnv1a64(const std::string& text) {
  uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

DatasetSplit SplitForGroup(const std::string& group) {
  const uint64_t bucket = Fnv1a64(group) % 10;
  if (bucket < 8) return DatasetSplit::kTrain;
  return bucket == 8 ? DatasetSplit::kVal : DatasetSplit::kTest;
}

std::vector<DatasetSplit> AssignTakeSplits(const std::vector<std::string>& paths,
                                           const std::vector<bool>& forced_test, int min_groups_to_top_up) {
  if (paths.size() != forced_test.size()) {
    throw MakeError("AssignTakeSplits", paths.size(), " paths but ", forced_test.size(), " forced_test flags");
  }
  std::map<std::string, DatasetSplit> group_split;           // group -> split
  std::map<std::string, std::set<std::string>> folder_groups;  // folder -> its groups
  std::vector<std::string> groups(paths.size());
  for (size_t i = 0; i < paths.size(); ++i) {
    groups[i] = TakeGroup(paths[i]);
    if (forced_test[i]) continue;
    group_split.emplace(groups[i], SplitForGroup(groups[i]));
    folder_groups[std::filesystem::path(paths[i]).parent_path().string()].insert(groups[i]);
  }
  for (const auto& [folder, members] : folder_groups) {
    if (static_cast<int>(members.size()) < min_groups_to_top_up) continue;
    for (DatasetSplit wanted : {DatasetSplit::kTest, DatasetSplit::kVal}) {
      const std::string* pick = nullptr;
      bool present = false;
      for (const std::string& g : members) {
        const DatasetSplit s = group_split.at(g);
        present = present || s == wanted;
        if (s == DatasetSplit::kTrain && (pick == nullptr || Fnv1a64(g) < Fnv1a64(*pick))) pick = &g;
      }
      if (!present && pick != nullptr) group_split[*pick] = wanted;
    }
  }
  std::vector<DatasetSplit> out(paths.size(), DatasetSplit::kTest);
  for (size_t i = 0; i < paths.size(); ++i) {
    if (!forced_test[i]) out[i] = group_split.at(groups[i]);
  }
  return out;
}

}  // namespace mdvae
