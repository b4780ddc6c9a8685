// mdvae build-dataset: import every BVH take under some folders into an AMASS
// dataset folder (30 Hz .npz per take + manifest.csv with a group-wise split).
#include <gflags/gflags.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "command.h"
#include "common/atomic_file.h"
#include "common/csv_line.h"
#include "common/error.h"
#include "common_flags.h"
#include "fitting/bvh_retargeter.h"
#include "fitting/take_split.h"
#include "io_torch/npy_tensor.h"
#include "motion/resample.h"
#include "retarget_flags.h"

DEFINE_string(test_dirs, "", "Comma-separated folders whose takes all go to the test split");
DEFINE_int32(dataset_workers, 2, "Takes imported in parallel");

namespace {

namespace fs = std::filesystem;

struct TakeRow {
  std::string take, source, split;
  int64_t frames = 0;
  double fps = 0, mean_mm = 0, max_mm = 0;
  int jump_frames_dropped = 0;  // at the take's own rate (RetargetOptions::trim_jumps)
  std::string error;
};

bool IsUnder(const fs::path& file, const fs::path& dir) {
  const auto rel = file.lexically_relative(dir);
  return !rel.empty() && *rel.begin() != "..";
}

// Residual summary of an already written take (re-runs skip the import).
void ReadExistingRow(const std::string& path, TakeRow* row) {
  const mdvae::Npz npz = mdvae::ReadNpz(path);
  const torch::Tensor res = npz.Tensor("joint_residuals").to(torch::kFloat64);
  row->frames = res.size(0);
  row->fps = npz.Get("mocap_framerate").ScalarAsDouble(path);
  row->mean_mm = 1000.0 * res.mean().item<double>();
  row->max_mm = 1000.0 * res.max().item<double>();
}

void DrawProgress(int done, int total) {
  const int width = 30;
  const int filled = total > 0 ? width * done / total : width;
  std::fprintf(stderr, "\r[%s%s] %d/%d takes", std::string(filled, '#').c_str(),
               std::string(width - filled, ' ').c_str(), done, total);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace

MDVAE_COMMAND(build_dataset, "build-dataset",
              "SRC_DIR... -o DATASET_DIR [--test_dirs DIR,...] [--body BODY.npz]",
              "Import every BVH take under the folders into a 30 Hz AMASS dataset") {
  using namespace mdvae;
  if (args.empty()) throw Error("build-dataset", "expected at least one SRC_DIR");
  const fs::path out_dir = app::RequireOutputFlag("build-dataset");
  std::vector<fs::path> test_dirs;
  for (const auto& d : SplitFlagList(FLAGS_test_dirs)) {
    if (!fs::is_directory(d)) throw Error("--test_dirs", "'" + d + "' is not a folder");
    test_dirs.push_back(fs::weakly_canonical(d));
  }
  std::vector<fs::path> takes;
  for (const auto& src : args) {
    if (!fs::is_directory(src)) throw Error(src, "not a folder");
    for (const auto& e : fs::recursive_directory_iterator(src)) {
      if (e.is_regular_file() && e.path().extension() == ".bvh") takes.push_back(fs::weakly_canonical(e.path()));
    }
  }
  std::sort(takes.begin(), takes.end());
  takes.erase(std::unique(takes.begin(), takes.end()), takes.end());
  if (takes.empty()) throw Error(args[0], "no .bvh files found");
  std::map<std::string, std::string> by_name;
  for (const auto& t : takes) {
    const auto [it, fresh] = by_name.emplace(t.stem().string(), t.string());
    if (!fresh) throw Error(t.string(), "take name clashes with " + it->second);
  }
  fs::create_directories(out_dir);

  const BodySkeleton skeleton = LoadBodySkeleton(app::BodyPathFromFlags());
  RetargetOptions options = app::RetargetOptionsFromFlags();
  options.fit.num_threads = 1;  // parallel over takes instead
  options.fit.log_summaries = false;

  std::vector<std::string> take_paths;
  std::vector<bool> forced_test;
  for (const auto& t : takes) {
    bool in_test = false;
    for (const auto& d : test_dirs) in_test = in_test || IsUnder(t, d);
    take_paths.push_back(t.string());
    forced_test.push_back(in_test);
  }
  const std::vector<DatasetSplit> splits = AssignTakeSplits(take_paths, forced_test);

  std::vector<TakeRow> rows(takes.size());
  std::atomic<size_t> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  auto worker = [&] {
    for (size_t i = next++; i < takes.size(); i = next++) {
      TakeRow& row = rows[i];
      const fs::path& src = takes[i];
      row.take = src.stem().string();
      row.source = src.string();
      row.split = DatasetSplitName(splits[i]);
      const std::string out = (out_dir / (row.take + ".npz")).string();
      try {
        if (fs::exists(out)) {
          ReadExistingRow(out, &row);
        } else {
          RetargetResult r = RetargetBvhFile(src.string(), skeleton, options);
          row.jump_frames_dropped = r.jump_frames_dropped;
          r = ResampleRetargetResult(r, skeleton, kDefaultTargetFps);
          WriteRetargetResult(out, r);
          row.frames = r.sequence.num_frames();
          row.fps = r.sequence.fps;
          row.mean_mm = 1000.0 * r.mean_residual;
          row.max_mm = 1000.0 * r.max_residual;
        }
      } catch (const std::exception& e) {
        row.error = e.what();
      }
      const int d = ++done;
      if (FLAGS_progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        DrawProgress(d, static_cast<int>(takes.size()));
      }
    }
  };
  std::vector<std::thread> workers;
  for (int w = 1; w < std::max(1, FLAGS_dataset_workers); ++w) workers.emplace_back(worker);
  worker();
  for (auto& w : workers) w.join();

  std::ostringstream csv;
  csv << "take,source,frames,fps,mean_residual_mm,max_residual_mm,split\n";
  int failed = 0, imported = 0;
  double sum_mean = 0, worst_mean = 0;
  std::map<std::string, int> split_counts;
  for (const auto& row : rows) {
    if (!row.error.empty()) {
      std::cerr << row.error << "\n";
      ++failed;
      continue;
    }
    char line[64];
    std::snprintf(line, sizeof(line), ",%lld,%g,%.2f,%.2f,", static_cast<long long>(row.frames),
                  row.fps, row.mean_mm, row.max_mm);
    csv << row.take << "," << row.source << line << row.split << "\n";
    ++imported;
    ++split_counts[row.split];
    sum_mean += row.mean_mm;
    worst_mean = std::max(worst_mean, row.mean_mm);
  }
  WriteFileAtomically((out_dir / "manifest.csv").string(), csv.str());
  int trimmed = 0;
  for (const auto& row : rows) trimmed += row.jump_frames_dropped > 0;
  std::printf("%d takes -> %s (train %d, val %d, test %d); mean joint residual %.1f mm "
              "(worst take %.1f mm); %d trimmed at jumps%s\n",
              imported, out_dir.c_str(), split_counts["train"], split_counts["val"],
              split_counts["test"], imported ? sum_mean / imported : 0.0, worst_mean, trimmed,
              failed ? (", " + std::to_string(failed) + " failed").c_str() : "");
  return failed ? 1 : 0;
}
