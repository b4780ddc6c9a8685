#include "npz_inputs.h"

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "common/atomic_file.h"
#include "common/error.h"

namespace mdvae::app {

std::string NpzInputs::OutputFor(const std::string& input, const std::string& out) const {
  const std::string path =
      to_folder ? (std::filesystem::path(out) / std::filesystem::path(input).filename()).string() : out;
  for (const std::string& f : files) CheckNotAnInput(path, {f});
  return path;
}

void CreateOutputFolder(const std::string& dir) {
  std::filesystem::create_directories(dir);
  if (const int stale = RemoveStaleTemporaries(dir)) {
    std::cerr << dir << ": removed " << stale << " temporary file(s) of a killed run\n";
  }
}

std::string NpzInputs::BvhOutputFor(const std::string& input, const std::string& bvh) const {
  return OutputFor(std::filesystem::path(input).replace_extension(".bvh").string(), bvh);
}

NpzInputs CollectNpzInputs(const std::vector<std::string>& args, const std::string& command) {
  if (args.empty()) throw Error(command, "no input file given");
  NpzInputs in;
  bool folder = false;
  for (const std::string& a : args) {
    if (std::filesystem::is_directory(a)) {
      folder = true;
      std::vector<std::string> in_dir;
      for (const auto& e : std::filesystem::directory_iterator(a)) {
        if (e.is_regular_file() && e.path().extension() == ".npz") in_dir.push_back(e.path().string());
      }
      std::sort(in_dir.begin(), in_dir.end());
      if (in_dir.empty()) throw Error(a, "folder holds no .npz file");
      in.files.insert(in.files.end(), in_dir.begin(), in_dir.end());
    } else {
      if (!std::filesystem::exists(a)) throw Error(a, "no such file");
      in.files.push_back(a);
    }
  }
  in.to_folder = folder || in.files.size() > 1;
  return in;
}

}  // namespace mdvae::app
