#include "study/svg_plot.h"

#include <gtest/gtest.h>

#include <regex>
#include <vector>

namespace mdvae {
namespace {

// A small well-formedness check: every tag closes in order, attributes are quoted, no raw
// '&' or '<' in text. Returns "" when well-formed, else what is wrong.
std::string XmlProblem(const std::string& xml) {
  std::vector<std::string> open;
  size_t i = 0;
  if (xml.rfind("<?xml", 0) == 0) i = xml.find("?>") + 2;
  bool root_closed = false;
  while (i < xml.size()) {
    if (xml[i] == '<') {
      const size_t end = xml.find('>', i);
      if (end == std::string::npos) return "unterminated tag";
      const std::string tag = xml.substr(i + 1, end - i - 1);
      if (tag.empty()) return "empty tag";
      if (tag[0] == '/') {
        if (open.empty() || open.back() != tag.substr(1)) return "mismatched </" + tag.substr(1) + ">";
        open.pop_back();
        if (open.empty()) root_closed = true;
      } else {
        if (root_closed) return "content after the root element";
        const std::regex element(R"(^([a-zA-Z]+)(\s+[a-zA-Z0-9:-]+="[^"<&]*(&[a-z]+;[^"<&]*)*")*\s*(/?)$)");
        std::smatch m;
        if (!std::regex_match(tag, m, element)) return "bad tag <" + tag + ">";
        if (m[4].str().empty()) open.push_back(m[1].str());
        else if (open.empty()) root_closed = true;
      }
      i = end + 1;
    } else if (xml[i] == '&') {
      const size_t semi = xml.find(';', i);
      const std::string entity = xml.substr(i, semi - i + 1);
      if (entity != "&amp;" && entity != "&lt;" && entity != "&gt;" && entity != "&quot;") return "raw &";
      i = semi + 1;
    } else {
      ++i;
    }
  }
  if (!open.empty()) return "unclosed <" + open.back() + ">";
  return root_closed ? "" : "no root element";
}

TEST(StudySvgPlot, IsWellFormedWithAxesLegendAndFront) {
  const std::vector<PlotPoint> points = {
      {0.01, 60, "gaussian", "baseline"}, {1.0, 40, "regression", "denoiser"}, {100, 30, "optimize:10", "denoiser"},
      {2.0, 45, "a<b & \"c\"", "baseline"}, {0.0, 70, "noisy", "noisy input"}};
  PlotOptions o;
  o.title = "MPJPE & time";
  o.x_label = "wall time (ms per frame)";
  o.y_label = "MPJPE (mm)";
  o.log_x = true;
  const std::string svg = ScatterPlotSvg(points, o, {0, 1, 2});
  EXPECT_EQ(XmlProblem(svg), "");  // the element an HTML page inlines
  EXPECT_EQ(svg.rfind("<svg ", 0), 0u);
  EXPECT_EQ(XmlProblem(SvgDocument(svg)), "");  // the file
  EXPECT_EQ(SvgDocument(svg).rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("a&lt;b &amp; &quot;c&quot;"), std::string::npos);
  EXPECT_NE(svg.find("wall time (ms per frame) (log scale)"), std::string::npos);
  EXPECT_NE(svg.find(">Pareto front<"), std::string::npos);
  EXPECT_NE(svg.find(">denoiser<"), std::string::npos);  // legend entry
  // Log axis: decades 0.01 .. 100 as ticks; the x = 0 point is left out.
  for (const char* t : {">0.01<", ">0.1<", ">1<", ">10<", ">100<"}) EXPECT_NE(svg.find(t), std::string::npos) << t;
  EXPECT_EQ(svg.find(">noisy<"), std::string::npos);
  // Three ringed front points and their dashed staircase.
  size_t rings = 0;
  for (size_t at = svg.find("class=\"front\""); at != std::string::npos; at = svg.find("class=\"front\"", at + 1)) ++rings;
  EXPECT_EQ(rings, 3u);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  // The checker itself rejects broken documents.
  EXPECT_NE(XmlProblem("<svg><g></svg>"), "");
  EXPECT_NE(XmlProblem("<svg><text>a & b</text></svg>"), "");
}

TEST(StudySvgPlot, LinearTicksAreNiceSteps) {
  EXPECT_EQ(LinearTicks(0, 10, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(LinearTicks(23, 61, 4), (std::vector<double>{30, 40, 50, 60}));
}

}  // namespace
}  // namespace mdvae
