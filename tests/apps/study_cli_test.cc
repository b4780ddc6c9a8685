// `mdvae study` end to end on a tiny dataset cut from the committed sample's ground truth:
// its numbers are evaluate's, a limited run resumes from its cache to the same CSV, a corrupt
// take is one line and skipped, and report.html holds the summary's values, the plots and the
// chosen clips' sequences.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/cli_runner.h"
#include "common/atomic_file.h"
#include "io_torch/npy_tensor.h"
#include "motion/motion_sequence.h"
#include "test_support.h"

namespace mdvae::testing {
namespace {

namespace fs = std::filesystem;

const char* const kStudySample = "data/samples/dataset-1_bye_active_001_joints-gaussian.npz";

// DIR/manifest.csv and four 45-frame takes of the sample's ground truth: va (val), tb, tc
// (test), xd (train).
std::string StudyTinyDataset() {
  const std::string dir = TempDir();
  const Npz npz = ReadNpz(SourceDir() + "/" + kStudySample);
  const torch::Tensor poses = npz.Tensor("gt_poses"), trans = npz.Tensor("gt_trans");
  std::string manifest = "take,source,frames,fps,mean_residual_mm,max_residual_mm,split\n";
  const std::vector<std::pair<std::string, std::string>> takes = {{"va", "val"}, {"tb", "test"}, {"tc", "test"},
                                                                   {"xd", "train"}};
  for (size_t k = 0; k < takes.size(); ++k) {
    const int64_t b = 45 * static_cast<int64_t>(k);
    MotionSequence seq;
    seq.root_orient = poses.slice(0, b, b + 45).slice(1, 0, 3);
    seq.pose_body = poses.slice(0, b, b + 45).slice(1, 3, 66);
    seq.pose_hand = poses.slice(0, b, b + 45).slice(1, 66, 72);
    seq.trans = trans.slice(0, b, b + 45);
    seq.betas = npz.Tensor("gt_betas");
    seq.fps = 30.0;
    WriteAmass(dir + "/" + takes[k].first + ".npz", seq);
    manifest += takes[k].first + ",sample,45,30,0,0," + takes[k].second + "\n";
  }
  WriteText(dir + "/manifest.csv", manifest);
  return dir;
}

std::vector<std::map<std::string, std::string>> ReadStudyCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream h(line);
    for (std::string f; std::getline(h, f, ',');) header.push_back(f);
  }
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::stringstream s(line);
    std::string f;
    for (size_t k = 0; k < header.size(); ++k) {
      if (!std::getline(s, f, ',')) f.clear();
      row[header[k]] = f;
    }
    rows.push_back(row);
  }
  return rows;
}

double StudyNum(const std::string& s) { return s.empty() ? NAN : std::stod(s); }

// A study CSV field as evaluate's CSV prints numbers ("%.6g"; empty stays empty).
std::string Printed6g(const std::string& field) {
  if (field.empty()) return "";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", std::stod(field));
  return buf;
}

// The study's CSV without its timing columns (what two runs of the same study share).
std::string StudyCsvWithoutTimes(const std::string& path) {
  std::string out;
  for (auto row : ReadStudyCsv(path)) {
    row.erase("wall_ms_per_frame");
    row.erase("cpu_ms_per_frame");
    for (const auto& [k, v] : row) out += k + "=" + v + ";";
    out += "\n";
  }
  return out;
}

TEST(StudyCli, NumbersAreEvaluatesOnTheSameFiles) {
  const std::string data = StudyTinyDataset(), out = TempDir() + "/study";
  const CliResult r = RunMdvae({"study", "--data", data, "-o", out, "--protocols", "estimator", "--methods",
                                "noisy,regression,optimize:2,finetune-clip:2,gaussian,kalman", "--model", "data/models/default", "--threads", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = ReadStudyCsv(out + "/study.csv");
  ASSERT_EQ(rows.size(), 12u);  // 2 test clips x 6 methods
  // Every (clip, method) against `evaluate --gt CLIP --pred PREDICTION` on the study's files.
  const std::map<std::string, std::string> label = {
      {"noisy", "noisy input"},       {"regression", "exported motion"}, {"optimize:2", "exported motion"},
      {"finetune-clip:2", "exported motion"}, {"gaussian", "fused joints"}, {"kalman", "fused joints"}};
  const std::map<std::string, std::string> columns = {
      {"mpjpe_mm", "mpjpe_mm"},         {"pa_mpjpe_mm", "pa_mpjpe_mm"},   {"v2v_mm", "v2v_mm"},
      {"accel_err_m_s2", "accel_err_m_s2"}, {"accel_m_s2", "accel_m_s2"}, {"skate_m_s", "skate_m_s"},
      {"wall_ms_per_frame", "runtime_ms_per_frame"}};
  int compared = 0;
  for (const auto& row : rows) {
    const std::string clip = out + "/clips/test/estimator/" + row.at("clip") + ".npz";
    const std::string pred = row.at("method") == "noisy"
                                 ? clip
                                 : out + "/predictions/estimator/" + row.at("method") + "/" + row.at("clip") + ".npz";
    const std::string report = TempDir() + "/report";
    const CliResult e = RunMdvae({"evaluate", "--gt", clip, "--pred", pred, "-o", report});
    ASSERT_EQ(e.exit_code, 0) << e.err;
    std::map<std::string, std::map<std::string, std::string>> by_label;
    for (const auto& er : ReadStudyCsv(report + ".csv")) by_label[er.at("row")] = er;
    const std::string l = label.at(row.at("method"));
    ASSERT_TRUE(by_label.count(l)) << l;
    // The estimator drops entries: each prediction row has its observed-entries twin; the
    // noisy input's own row is scored on its observed entries already.
    const std::string twin = l == "noisy input" ? l : l + " (observed entries)";
    ASSERT_TRUE(by_label.count(twin)) << twin;
    // evaluate's CSV prints %.6g: the study's value (10 digits) printed so must be that text.
    for (const auto& [study_col, eval_col] : columns) {
      const std::string expected = by_label[l].at(eval_col);
      EXPECT_EQ(Printed6g(row.at(study_col)), expected) << row.at("method") << " " << study_col;
      if (!expected.empty()) ++compared;
    }
    EXPECT_EQ(Printed6g(row.at("obs_mpjpe_mm")), by_label[twin].at("mpjpe_mm")) << row.at("method");
    EXPECT_EQ(Printed6g(row.at("obs_accel_err_m_s2")), by_label[twin].at("accel_err_m_s2")) << row.at("method");
    EXPECT_EQ(Printed6g(row.at("gt_accel_m_s2")), by_label["ground truth"].at("accel_m_s2"));
    EXPECT_EQ(Printed6g(row.at("gt_skate_m_s")), by_label["ground truth"].at("skate_m_s"));
    if (row.at("method") != "noisy") {
      EXPECT_TRUE(std::isfinite(StudyNum(row.at("wall_ms_per_frame"))));
    }
    if (row.at("method") == "regression") {
      EXPECT_TRUE(std::isfinite(StudyNum(row.at("v2v_mm"))));
    }
    if (row.at("method") == "kalman") {
      EXPECT_NE(row.at("params"), "");
    }
  }
  EXPECT_GT(compared, 60);
  // The outputs are there, and the summary names the tuned settings.
  for (const char* f : {"summary.md", "tuning.csv", "estimator_mpjpe_vs_runtime.svg", "estimator_accel_vs_mpjpe.svg"}) {
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  }
  EXPECT_NE(ReadFileToString(out + "/summary.md").find("Baselines tuned on the validation split"), std::string::npos);
}

TEST(StudyCli, ALimitedRunResumesFromItsCacheToTheSameCsv) {
  const std::string data = StudyTinyDataset(), full = TempDir() + "/full", part = TempDir() + "/part";
  const std::vector<std::string> common = {"--data", data, "--protocols", "joints-gaussian,estimator", "--methods",
                                           "noisy,baselines", "--threads", "1"};
  auto study = [&](const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args = {"study", "-o", out};
    args.insert(args.end(), common.begin(), common.end());
    args.insert(args.end(), extra.begin(), extra.end());
    return RunMdvae(args);
  };
  CliResult r = study(full, {});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("study: 24 cell(s) computed, 0 reused from the cache, 0 failed of 24"), std::string::npos)
      << r.out;
  // Stopped after 10 cells: no report yet.
  r = study(part, {"--study_max_new_cells", "10"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("study: 10 cell(s) computed, 0 reused"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(part + "/study.csv"));
  std::map<std::string, fs::file_time_type> cached;
  for (const auto& e : fs::recursive_directory_iterator(part + "/cells")) {
    if (e.is_regular_file()) cached[e.path().string()] = e.last_write_time();
  }
  EXPECT_EQ(cached.size(), 10u);
  r = study(part, {});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("study: 14 cell(s) computed, 10 reused from the cache, 0 failed of 24; 0 clip(s) made"),
            std::string::npos)
      << r.out;
  for (const auto& [path, time] : cached) EXPECT_EQ(fs::last_write_time(path), time) << path;  // not recomputed
  EXPECT_EQ(StudyCsvWithoutTimes(part + "/study.csv"), StudyCsvWithoutTimes(full + "/study.csv"));
  EXPECT_EQ(ReadFileToString(part + "/tuning.csv"), ReadFileToString(full + "/tuning.csv"));
  // Another tuned setting (as a changed grid would choose): only that baseline's cells rerun.
  const std::string tuning = part + "/tuning/estimator/gaussian.csv";
  std::string text = ReadFileToString(tuning);
  const size_t chosen = text.find(",1\n");
  ASSERT_NE(chosen, std::string::npos);
  text[chosen + 1] = '0';
  text.replace(text.find(",0\n"), 3, ",1\n");  // the first setting of the grid now
  WriteText(tuning, text);
  r = study(part, {});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("study: 2 cell(s) computed, 22 reused"), std::string::npos) << r.out;
  for (const auto& row : ReadStudyCsv(part + "/study.csv")) {
    if (row.at("protocol") == "estimator" && row.at("method") == "gaussian") {
      EXPECT_EQ(row.at("params"), "sigma_frames=1");
    }
  }
  // Other noisy clips would mix two studies in one folder: refused.
  ExpectOneErrorLine(study(part, {"--study_seed", "7"}), {"settings.txt", "other settings", "seed 3000"});
}

TEST(StudyCli, ACorruptTakeIsOneLineAndTheRestIsScored) {
  const std::string data = StudyTinyDataset(), out = TempDir() + "/study";
  WriteText(data + "/tc.npz", "PK\x03\x04 not really a zip");
  const CliResult r = RunMdvae({"study", "--data", data, "-o", out, "--protocols", "joints-gaussian", "--methods",
                                "noisy,savgol", "--threads", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = r.ErrorLines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_NE(lines[0].find("tc.npz"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("(skipped)"), std::string::npos) << lines[0];
  const auto rows = ReadStudyCsv(out + "/study.csv");
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& row : rows) EXPECT_EQ(row.at("clip"), "tb");
}

// The viewer's data block of a page (view/viewer_page.cc writes it as JSON in a script tag).
nlohmann::json StudyViewerData(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"mdvae-viewer-data\">";
  const size_t begin = html.find(open);
  if (begin == std::string::npos) return nullptr;
  const size_t end = html.find("</script>", begin);
  return nlohmann::json::parse(html.substr(begin + open.size(), end - begin - open.size()));
}

// summary.md's rows of the means tables, as the cells of the HTML table print them.
std::vector<std::string> SummaryRowsAsHtml(const std::string& summary_md) {
  std::vector<std::string> rows;
  std::istringstream in(summary_md);
  bool in_means = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("## ", 0) == 0) in_means = line.find("Baselines tuned") == std::string::npos;
    if (!in_means || line.rfind("| ", 0) != 0 || line.rfind("| method", 0) == 0) continue;
    std::string html = "<tr>", cell;
    std::istringstream fields(line.substr(2));
    while (std::getline(fields, cell, '|')) {
      const size_t b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
      html += "<td>" + (b == std::string::npos ? std::string() : cell.substr(b, e - b + 1)) + "</td>";
    }
    rows.push_back(html + "</tr>");
  }
  return rows;
}

TEST(StudyCli, TheHtmlReportHoldsTheTablePlotsAndChosenClips) {
  const std::string data = StudyTinyDataset(), out = TempDir() + "/study";
  const std::vector<std::string> common = {"study", "--data", data, "-o", out, "--protocols",
                                           "joints-gaussian,estimator", "--methods", "noisy,regression,gaussian",
                                           "--model", "data/models/default", "--threads", "1", "--progress=false"};
  std::vector<std::string> args = common;
  args.insert(args.end(), {"--study_view_clips", "1", "--study_view_max_frames", "40"});
  const CliResult r = RunMdvae(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("study: wrote " + out + "/report.html"), std::string::npos) << r.out;
  const std::string html = ReadFileToString(out + "/report.html");
  // Every means row of summary.md (2 protocols x 3 methods), with the same printed values.
  const std::vector<std::string> rows = SummaryRowsAsHtml(ReadFileToString(out + "/summary.md"));
  ASSERT_EQ(rows.size(), 6u);
  std::string unmarked = html;  // the Pareto rows carry a class
  const std::string pareto = "<tr class=\"mdvae-pareto\">";
  for (size_t at; (at = unmarked.find(pareto)) != std::string::npos;) unmarked.replace(at, pareto.size(), "<tr>");
  EXPECT_NE(html.find(pareto), std::string::npos);
  for (const std::string& row : rows) EXPECT_NE(unmarked.find(row), std::string::npos) << row;
  EXPECT_NE(html.find("mdvae-tuning-table"), std::string::npos);
  // The four plots, inline (no XML declaration inside the page).
  size_t svgs = 0;
  for (size_t at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1)) ++svgs;
  EXPECT_GE(svgs, 4u);
  EXPECT_NE(html.find("MPJPE against run time"), std::string::npos);
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
  // The viewer: one clip per protocol (the first of the two test takes), ground truth, noisy
  // input and both methods, cut to 40 of the 45 frames, measured against the ground truth.
  const nlohmann::json viewer = StudyViewerData(html);
  ASSERT_TRUE(viewer.is_object());
  ASSERT_EQ(viewer["clips"].size(), 2u);
  EXPECT_EQ(viewer["clips"][0]["name"], "joints-gaussian / tb");
  EXPECT_EQ(viewer["clips"][1]["name"], "estimator / tb");
  for (const auto& clip : viewer["clips"]) {
    std::set<std::string> labels;
    for (const auto& s : clip["sequences"]) {
      labels.insert(s["label"].get<std::string>());
      EXPECT_EQ(s["frames"], 40) << s["label"];
      EXPECT_EQ(s["noise_variance"].is_null(), s["label"] != "regression") << s["label"];
    }
    EXPECT_EQ(labels, (std::set<std::string>{"ground truth", "noisy input", "regression", "gaussian"}));
    EXPECT_EQ(clip["sequences"][clip["reference"].get<int>()]["label"], "ground truth");
  }
  // Without a viewer the page keeps the tables and plots; every cell comes from the cache.
  args = common;
  args.insert(args.end(), {"--study_view_clips", "0"});
  ASSERT_EQ(RunMdvae(args).exit_code, 0);
  const std::string plain = ReadFileToString(out + "/report.html");
  EXPECT_TRUE(StudyViewerData(plain).is_null());
  EXPECT_NE(plain.find("mdvae-study-table"), std::string::npos);
  EXPECT_NE(plain.find("<svg"), std::string::npos);
  EXPECT_LT(plain.size(), html.size());
}

TEST(StudyCli, RefusesToTuneOnTheScoredSplit) {
  const std::string data = StudyTinyDataset();
  ExpectOneErrorLine(RunMdvae({"study", "--data", data, "-o", TempDir() + "/s", "--split", "val", "--methods", "gaussian"}),
                     {"--split", "both 'val'"});
  ExpectOneErrorLine(RunMdvae({"study", "--data", data, "-o", TempDir() + "/s", "--methods", "regression"}),
                     {"--model", "denoiser folder"});
}

}  // namespace
}  // namespace mdvae::testing
