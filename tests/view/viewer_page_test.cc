// The viewer page writer (view/viewer_page.h): what the page carries decodes back to its inputs,
// the per-frame error is the hand-computed MPJPE, nothing in it reaches the network or can
// close its script elements, and a bad page is refused without writing a file.
#include "view/viewer_page.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "test_support.h"
#include "view/internal/base64.h"
#include "view/internal/viewer_assets.h"

namespace mdvae::testing {
namespace {

using view_internal::Base64Decode;
using view_internal::Base64Encode;

// Joints of frame f, joint k: a distinct value per coordinate.
ViewerSequence ViewerRampSequence(const std::string& label, int64_t frames) {
  ViewerSequence s;
  s.label = label;
  s.num_frames = frames;
  for (int64_t f = 0; f < frames; ++f) {
    for (int k = 0; k < 22; ++k) {
      s.joints.push_back(0.01f * k + 0.1f * f);
      s.joints.push_back(-0.02f * k);
      s.joints.push_back(1.0f + 0.03f * k);
    }
  }
  return s;
}

nlohmann::json ViewerPageData(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"mdvae-viewer-data\">";
  const size_t begin = html.find(open);
  EXPECT_NE(begin, std::string::npos);
  const size_t end = html.find("</script>", begin);
  return nlohmann::json::parse(html.substr(begin + open.size(), end - begin - open.size()));
}

template <typename T>
std::vector<T> DecodeViewerArray(const nlohmann::json& text) {
  const std::vector<uint8_t> bytes = Base64Decode(text.get<std::string>());
  EXPECT_EQ(bytes.size() % sizeof(T), 0u);
  std::vector<T> out(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), bytes.size());
  return out;
}

size_t CountOccurrences(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(ViewerBase64, RoundTripsEveryLength) {
  for (size_t n = 0; n < 10; ++n) {
    std::vector<uint8_t> bytes;
    for (size_t i = 0; i < n; ++i) bytes.push_back(static_cast<uint8_t>(37 * i + 250));
    EXPECT_EQ(Base64Decode(Base64Encode(bytes.data(), n)), bytes) << n;
  }
  const std::string man = "Man";
  EXPECT_EQ(Base64Encode(reinterpret_cast<const uint8_t*>(man.data()), 3), "TWFu");  // RFC 4648's example
  EXPECT_EQ(Base64Encode(reinterpret_cast<const uint8_t*>(man.data()), 1), "TQ==");
  EXPECT_NE(ErrorOf([] { Base64Decode("TQ="); }).find("not a multiple of 4"), std::string::npos);
  EXPECT_NE(ErrorOf([] { Base64Decode("T*=="); }).find("bad character"), std::string::npos);
}

// The per-frame error is the mean joint distance over the joints finite in both, in mm.
TEST(ViewerPage, PerFrameErrorIsTheMeanOverCommonJoints) {
  const ViewerSequence reference = ViewerRampSequence("gt", 3);
  ViewerSequence shifted = reference;
  shifted.label = "shifted";
  for (int64_t f = 0; f < 3; ++f) {
    for (int k = 0; k < 22; ++k) {
      // Frame f: joint k moved by (3, 4, 0) * (f + 1) * (k < 11 ? 1 : 2) mm.
      const float scale = 0.001f * (f + 1) * (k < 11 ? 1 : 2);
      shifted.joints[(f * 22 + k) * 3] += 3 * scale;
      shifted.joints[(f * 22 + k) * 3 + 1] += 4 * scale;
    }
  }
  // Frame 1: the 11 joints moved twice as far are not seen; frame 2: no joint is.
  for (int k = 11; k < 22; ++k) shifted.joints[(22 + k) * 3 + 2] = NAN;
  for (int k = 0; k < 22; ++k) shifted.joints[(44 + k) * 3] = NAN;
  const std::vector<float> error = PerFrameJointErrorMm(shifted, reference);
  ASSERT_EQ(error.size(), 3u);
  EXPECT_NEAR(error[0], (11 * 5.0 + 11 * 10.0) / 22, 1e-3);  // 7.5 mm
  EXPECT_NEAR(error[1], 10.0, 1e-3);                         // the 11 seen joints: 5 mm * 2
  EXPECT_TRUE(std::isnan(error[2]));
  EXPECT_NE(ErrorOf([&] { PerFrameJointErrorMm(ViewerRampSequence("short", 2), reference); }).find("2 frames"),
            std::string::npos);
}

TEST(ViewerPage, EmbeddedDataDecodesToTheInputs) {
  ViewerClip clip;
  clip.name = "walk";
  clip.fps = 25;
  clip.sequences = {ViewerRampSequence("ground truth", 4), ViewerRampSequence("noisy", 4)};
  clip.sequences[1].joints[5] = NAN;
  clip.sequences[1].joints[100] += 0.25f;
  for (int i = 0; i < 4 * 22; ++i) clip.sequences[1].noise_variance.push_back(1e-4f * i);
  clip.sequences[0].color = "#123abc";
  clip.reference = 0;
  ViewerPage page;
  page.title = "two motions";
  page.extra_html_sections = {"<table id=\"results\"><tr><td>1</td></tr></table>"};
  page.clips = {clip};
  const std::string html = RenderViewerPage(page);
  const nlohmann::json data = ViewerPageData(html);
  ASSERT_EQ(data["clips"].size(), 1u);
  const nlohmann::json& c = data["clips"][0];
  EXPECT_EQ(c["name"], "walk");
  EXPECT_EQ(c["fps"], 25.0);
  EXPECT_EQ(c["frames"], 4);
  EXPECT_EQ(c["reference"], 0);
  EXPECT_EQ(c["joint_names"].size(), 22u);
  EXPECT_EQ(c["joint_names"][15], "head");
  EXPECT_EQ(c["parents"][15], 12);
  for (size_t i = 0; i < 2; ++i) {
    const nlohmann::json& s = c["sequences"][i];
    EXPECT_EQ(s["label"], clip.sequences[i].label);
    const std::vector<float> joints = DecodeViewerArray<float>(s["joints"]);
    ASSERT_EQ(joints.size(), clip.sequences[i].joints.size());
    // Bit for bit, NaN included.
    EXPECT_EQ(std::memcmp(joints.data(), clip.sequences[i].joints.data(), joints.size() * 4), 0);
  }
  EXPECT_EQ(c["sequences"][0]["color"], "#123abc");
  EXPECT_EQ(c["sequences"][1]["color"].get<std::string>().size(), 7u);  // from the palette
  EXPECT_TRUE(c["sequences"][0]["noise_variance"].is_null());
  EXPECT_EQ(DecodeViewerArray<float>(c["sequences"][1]["noise_variance"]), clip.sequences[1].noise_variance);
  EXPECT_TRUE(c["sequences"][0]["error_mm"].is_null());  // the reference has no curve
  EXPECT_EQ(DecodeViewerArray<float>(c["sequences"][1]["error_mm"]),
            PerFrameJointErrorMm(clip.sequences[1], clip.sequences[0]));
  // The extra section sits above the viewer, as given.
  const size_t table = html.find("<table id=\"results\">");
  ASSERT_NE(table, std::string::npos);
  EXPECT_LT(table, html.find("<div id=\"mdvae-viewer\">"));
}

// Self-contained: no element loads anything, and no text of the inputs can end a script.
TEST(ViewerPage, IsSelfContainedAndLabelsCannotCloseItsScripts) {
  ViewerClip clip;
  clip.name = "</script><script>alert(1)</script>";
  clip.sequences = {ViewerRampSequence("<!-- a & b </SCRIPT>", 2)};
  ViewerPage page;
  page.title = "<b>title</b>";
  page.clips = {clip};
  const std::string html = RenderViewerPage(page);
  EXPECT_EQ(CountOccurrences(html, "<script"), 3u);  // data, three.js, the viewer
  EXPECT_EQ(CountOccurrences(html, "</script>"), 3u);
  EXPECT_EQ(CountOccurrences(html, "<!--"), 0u);
  EXPECT_EQ(CountOccurrences(html, "src="), 0u);
  EXPECT_EQ(CountOccurrences(html, "<link"), 0u);
  EXPECT_EQ(CountOccurrences(html, "import("), 0u);
  EXPECT_NE(html.find("<title>&lt;b&gt;title&lt;/b&gt;</title>"), std::string::npos);
  const nlohmann::json data = ViewerPageData(html);
  EXPECT_EQ(data["clips"][0]["name"], clip.name);
  EXPECT_EQ(data["clips"][0]["sequences"][0]["label"], clip.sequences[0].label);
  // The inlined assets themselves: the three.js bundle and the viewer's files.
  for (const char* asset : {view_internal::ThreeViewerJs(), view_internal::ViewerJs(), view_internal::ViewerCss()}) {
    std::string lower(asset);
    for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    EXPECT_EQ(CountOccurrences(lower, "</script"), 0u);
    EXPECT_EQ(CountOccurrences(lower, "<!--"), 0u);
  }
  EXPECT_GT(std::strlen(view_internal::ThreeViewerJs()), 100000u);
  EXPECT_NE(std::string(view_internal::ThreeViewerJs()).find("OrbitControls"), std::string::npos);
  EXPECT_NE(std::string(view_internal::ViewerJs()).find("window.mdvaeViewer"), std::string::npos);
}

TEST(ViewerPage, RefusesBadClipsAndWritesNothing) {
  const std::string dir = TempDir();
  const std::string path = dir + "/view.html";
  auto page_with = [](ViewerClip clip) {
    ViewerPage page;
    page.clips = {std::move(clip)};
    return page;
  };
  ViewerClip ok;
  ok.name = "clip";
  ok.sequences = {ViewerRampSequence("a", 3), ViewerRampSequence("b", 2)};
  ViewerClip mismatched = ok;
  mismatched.reference = 0;
  EXPECT_EQ(ErrorOf([&] { WriteViewerPage(page_with(mismatched), {}, path); }),
            "clip: sequence 'b' has 2 frames, reference 'a' has 3");
  ViewerClip nan_only = ok;
  for (float& v : nan_only.sequences[1].joints) v = NAN;
  EXPECT_EQ(ErrorOf([&] { WriteViewerPage(page_with(nan_only), {}, path); }),
            "clip: sequence 'b' has no finite joint position");
  ViewerClip bad_color = ok;
  bad_color.sequences[0].color = "red";
  EXPECT_EQ(ErrorOf([&] { WriteViewerPage(page_with(bad_color), {}, path); }),
            "clip: sequence 'a' colour 'red' is not #rrggbb");
  ViewerClip short_buffer = ok;
  short_buffer.sequences[0].joints.pop_back();
  EXPECT_NE(ErrorOf([&] { WriteViewerPage(page_with(short_buffer), {}, path); }).find("expected 3x22x3"),
            std::string::npos);
  ViewerClip bad_reference = ok;
  bad_reference.reference = 2;
  EXPECT_NE(ErrorOf([&] { WriteViewerPage(page_with(bad_reference), {}, path); }).find("reference 2"),
            std::string::npos);
  EXPECT_EQ(ErrorOf([&] { WriteViewerPage(ViewerPage{}, {}, path); }), "viewer page: has no clip to show");
  EXPECT_FALSE(std::filesystem::exists(path));
  // Without a reference, sequences of different lengths play together (no error curve).
  WriteViewerPage(page_with(ok), {}, path);
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_TRUE(ViewerPageData(ReadFileToString(path))["clips"][0]["sequences"][1]["error_mm"].is_null());
}

// Several clips on one page (the study report's chosen clips), each with its own frames.
TEST(ViewerPage, CarriesSeveralClips) {
  ViewerPage page;
  for (int64_t frames : {2, 5}) {
    ViewerClip clip;
    clip.name = "clip " + std::to_string(frames);
    clip.sequences = {ViewerRampSequence("gt", frames), ViewerRampSequence("method", frames)};
    clip.reference = 0;
    page.clips.push_back(clip);
  }
  const nlohmann::json data = ViewerPageData(RenderViewerPage(page));
  ASSERT_EQ(data["clips"].size(), 2u);
  EXPECT_EQ(data["clips"][0]["frames"], 2);
  EXPECT_EQ(data["clips"][1]["frames"], 5);
  EXPECT_EQ(DecodeViewerArray<float>(data["clips"][1]["sequences"][1]["error_mm"]).size(), 5u);
}

}  // namespace
}  // namespace mdvae::testing
