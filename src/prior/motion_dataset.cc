#include "prior/motion_dataset.h"

#include <glog/logging.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "common/atomic_file.h"
#include "common/csv_line.h"
#include "common/error.h"
#include "io_torch/npy_tensor.h"
#include "motion/motion_sequence.h"
#include "motion/motion_state.h"
#include "motion/resample.h"
#include "motion/windows.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

// Bumped when the window preparation changes, so stale caches are rebuilt.
constexpr const char* kCacheVersion = "mdvae-windows-v2";

// FNV-1a, 64 bit: stable across compilers and runs (std::hash is not).
struct Fnv1a {
  uint64_t h = 1469598103934665603ull;
  void Add(const std::string& bytes) {
    for (const unsigned char c : bytes) {
      h ^= c;
      h *= 1099511628211ull;
    }
    h ^= 0xff;  // separator, so ("ab","c") != ("a","bc")
    h *= 1099511628211ull;
  }
  std::string Hex() const {
    std::ostringstream s;
    s << std::hex << h;
    return s.str();
  }
};

std::string CacheKey(const std::string& manifest_path, const std::vector<std::string>& take_paths,
                     const MotionDatasetOptions& o) {
  Fnv1a f;
  f.Add(kCacheVersion);
  f.Add(ReadFileToString(manifest_path));
  f.Add(o.split);
  f.Add(std::to_string(o.window) + "/" + std::to_string(o.stride) + "/" +
        std::to_string(StateLayout::kDim));
  for (const double v : o.speeds) f.Add(std::to_string(v));
  f.Add(ReadFileToString(o.body_path));
  for (const auto& p : take_paths) f.Add(p + ":" + std::to_string(std::filesystem::file_size(p)));
  return f.Hex();
}

std::string JoinLines(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "\n" : "") + v[i];
  return s;
}

std::vector<std::string> SplitLines(const std::string& s) {
  std::vector<std::string> out;
  std::string line;
  std::istringstream in(s);
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

std::vector<int64_t> ToVector(const torch::Tensor& t) {
  const auto c = t.to(torch::kInt64).contiguous();
  return std::vector<int64_t>(c.data_ptr<int64_t>(), c.data_ptr<int64_t>() + c.numel());
}

torch::Tensor FromVector(const std::vector<int64_t>& v) {
  return torch::tensor(v, torch::kInt64);
}

// The cache if its key matches, else nothing (a corrupt cache is rebuilt, with a warning).
bool TryReadCache(const std::string& path, const std::string& key, MotionDataset* out) {
  if (!std::filesystem::exists(path)) return false;
  try {
    const Npz npz = ReadNpz(path);
    if (!npz.Has("key") || npz.Get("key").text != key) return false;
    out->windows = npz.Tensor("windows").to(torch::kFloat32);
    out->takes = SplitLines(npz.Get("takes").text);
    out->take_index = ToVector(npz.Tensor("take_index"));
    out->starts = ToVector(npz.Tensor("starts"));
    const auto speed = npz.Tensor("speed").to(torch::kFloat64).contiguous();
    out->speed.assign(speed.data_ptr<double>(), speed.data_ptr<double>() + speed.numel());
    out->from_cache = true;
    return true;
  } catch (const Error& e) {
    LOG(WARNING) << e.what() << " (rebuilding the window cache)";
    return false;
  }
}

void WriteCache(const std::string& path, const std::string& key, const MotionDataset& d) {
  Npz npz;
  npz.Set("key", NpyArray::FromString(key));
  npz.Set("windows", d.windows);
  npz.Set("takes", NpyArray::FromString(JoinLines(d.takes)));
  npz.Set("take_index", FromVector(d.take_index));
  npz.Set("starts", FromVector(d.starts));
  npz.Set("speed", torch::tensor(d.speed, torch::kFloat64));
  try {
    WriteNpz(path, npz, /*compress=*/false);
  } catch (const Error& e) {  // a read-only dataset still trains, just slower next time
    LOG(WARNING) << e.what() << " (window cache not written)";
  }
}

}  // namespace

std::vector<ManifestRow> ReadManifest(const std::string& manifest_path) {
  if (!std::filesystem::exists(manifest_path)) {
    throw Error(manifest_path, "manifest not found (run `mdvae build-dataset` first)");
  }
  std::istringstream in(ReadFileToString(manifest_path));
  std::string line;
  if (!std::getline(in, line)) throw Error(manifest_path, "empty manifest");
  const auto header = SplitCsvLine(line);
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* need : {"take", "frames", "fps", "split"}) {
    if (!col.count(need)) throw MakeError(manifest_path, "missing column '", need, "'");
  }
  std::vector<ManifestRow> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const auto cells = SplitCsvLine(line);
    if (cells.size() < header.size()) {
      throw MakeError(manifest_path, "line ", line_no, " has ", cells.size(), " columns, expected ",
                      header.size());
    }
    ManifestRow r;
    r.take = cells[col["take"]];
    if (col.count("source")) r.source = cells[col["source"]];
    r.split = cells[col["split"]];
    try {
      r.frames = std::stoll(cells[col["frames"]]);
      r.fps = std::stod(cells[col["fps"]]);
    } catch (const std::exception&) {
      throw MakeError(manifest_path, "line ", line_no, ": frames/fps are not numbers");
    }
    if (r.take.empty()) throw MakeError(manifest_path, "line ", line_no, ": empty take name");
    rows.push_back(r);
  }
  return rows;
}

std::string WindowCachePath(const std::string& dataset_dir, const std::string& split,
                            const std::vector<double>& speeds) {
  std::string name = "windows_" + split;
  if (speeds != std::vector<double>{1.0}) {
    name += "_speeds";
    for (const double v : speeds) {
      std::ostringstream s;
      s << v;
      name += "_" + s.str();
    }
  }
  return (std::filesystem::path(dataset_dir) / (name + ".npz")).string();
}

MotionDataset LoadMotionDataset(const std::string& dataset_dir, const MotionDatasetOptions& options) {
  const std::filesystem::path dir(dataset_dir);
  const std::string manifest = (dir / "manifest.csv").string();
  const auto rows = ReadManifest(manifest);
  std::vector<std::string> takes, take_paths;
  for (const auto& r : rows) {
    if (r.split != options.split) continue;
    const std::string p = (dir / (r.take + ".npz")).string();
    if (!std::filesystem::exists(p)) {
      throw Error(p, "take listed in " + manifest + " not found");
    }
    takes.push_back(r.take);
    take_paths.push_back(p);
  }
  if (takes.empty()) throw MakeError(manifest, "no takes in split '", options.split, "'");
  if (options.speeds.empty()) throw Error("speeds", "no playback speed given");
  for (const double v : options.speeds) {
    if (!(v >= 0.5 && v <= 2.0)) throw MakeError("speeds", "each must be in [0.5, 2], got ", v);
  }
  if (!std::filesystem::exists(options.body_path)) {
    throw Error(options.body_path, "body model not found (run `mdvae make-body` or pass --body)");
  }

  const std::string cache = WindowCachePath(dataset_dir, options.split, options.speeds);
  const std::string key = CacheKey(manifest, take_paths, options);
  MotionDataset out;
  if (!(options.use_cache && TryReadCache(cache, key, &out))) {
    const BodyModel body = BodyModel::Load(options.body_path);
    WindowOptions wo;
    wo.frames = options.window;
    wo.stride = options.stride;
    std::vector<torch::Tensor> parts;
    for (size_t i = 0; i < take_paths.size(); ++i) {
      const MotionSequence captured = ReadAmass(take_paths[i]);
      for (const double speed : options.speeds) {
        // Played at `speed`: the same poses, their times divided by it.
        MotionSequence seq = captured;
        seq.fps *= speed;
        if (std::abs(seq.fps - kDefaultTargetFps) > 1e-6) seq = ResampleSequence(seq, kDefaultTargetFps);
        if (seq.num_frames() < options.window + 1) continue;
        const StateWindows w = MakeStateWindows(StateFromSequence(seq, body), wo);
        parts.push_back(w.x.to(torch::kFloat32));
        for (const int64_t s : w.starts) {
          out.take_index.push_back(static_cast<int64_t>(i));
          out.starts.push_back(s);
          out.speed.push_back(speed);
        }
      }
    }
    if (parts.empty()) {
      throw MakeError(manifest, "split '", options.split, "' has no take of at least ",
                      options.window + 1, " frames");
    }
    out.windows = torch::cat(parts, 0).contiguous();
    out.takes = takes;
    if (options.use_cache) WriteCache(cache, key, out);
  }
  std::map<std::string, std::string> source_of_take;
  for (const auto& r : rows) source_of_take[r.take] = r.source;
  out.take_sources.clear();
  for (const std::string& t : out.takes) out.take_sources.push_back(source_of_take[t]);
  if (options.max_windows > 0 && out.size() > options.max_windows) {
    // Evenly spaced over the whole set, so that a capped run (an ablation) still sees every
    // source and style rather than the first takes in manifest order.
    const int64_t W = out.size(), n = options.max_windows;
    std::vector<int64_t> keep(n);
    for (int64_t i = 0; i < n; ++i) keep[i] = i * W / n;
    std::vector<int64_t> take_index(n);
    std::vector<int64_t> starts(n);
    std::vector<double> speed(n);
    for (int64_t i = 0; i < n; ++i) {
      take_index[i] = out.take_index[keep[i]];
      starts[i] = out.starts[keep[i]];
      speed[i] = out.speed[keep[i]];
    }
    out.windows = out.windows.index_select(0, torch::tensor(keep, torch::kInt64)).contiguous();
    out.take_index = std::move(take_index);
    out.starts = std::move(starts);
    out.speed = std::move(speed);
  }
  return out;
}

}  // namespace mdvae
