#include "view/viewer_page.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/error.h"
#include "kernels/joint_names.h"
#include "view/internal/base64.h"
#include "view/internal/viewer_assets.h"

namespace mdvae {
namespace {

using view_internal::Base64OfArray;

// Colours of sequences given none, by position (readable on the page's dark background).
const char* const kPalette[] = {"#ff6b6b", "#4dabf7", "#51cf66", "#fcc419", "#cc5de8", "#ff922b", "#22b8cf", "#f06595"};

bool IsHexColor(const std::string& c) {
  if (c.size() != 7 || c[0] != '#') return false;
  for (size_t i = 1; i < 7; ++i) {
    if (!std::isxdigit(static_cast<unsigned char>(c[i]))) return false;
  }
  return true;
}

void CheckSequence(const ViewerSequence& s, const std::string& where) {
  const std::string who = "sequence '" + s.label + "' ";
  if (s.num_frames < 1) throw MakeError(where, who, "has no frame");
  if (static_cast<int64_t>(s.joints.size()) != s.num_frames * kNumBodyJoints * 3) {
    throw MakeError(where, who, "holds ", s.joints.size(), " joint values, expected ", s.num_frames, "x22x3");
  }
  if (!s.noise_variance.empty() && static_cast<int64_t>(s.noise_variance.size()) != s.num_frames * kNumBodyJoints) {
    throw MakeError(where, who, "holds ", s.noise_variance.size(), " noise variances, expected ", s.num_frames, "x22");
  }
  bool any_finite = false;
  for (float v : s.joints) any_finite = any_finite || std::isfinite(v);
  if (!any_finite) throw MakeError(where, who, "has no finite joint position");
  if (!s.color.empty() && !IsHexColor(s.color)) throw MakeError(where, who, "colour '", s.color, "' is not #rrggbb");
}

void CheckMesh(const ViewerMesh& m, const ViewerClip& clip, const std::string& where) {
  if (m.sequence < 0 || m.sequence >= static_cast<int64_t>(clip.sequences.size())) {
    throw MakeError(where, "mesh names sequence ", m.sequence, " of ", clip.sequences.size());
  }
  const int64_t frames = clip.sequences[m.sequence].num_frames;
  const size_t v = m.rest_vertices.size() / 3, j = m.parents.size();
  if (v == 0 || m.rest_vertices.size() != v * 3 || m.faces.empty() || m.faces.size() % 3 != 0 ||
      m.skin_joints.size() != v * 4 || m.skin_weights.size() != v * 4 || j == 0 || j > 255 ||
      m.rest_joints.size() != j * 3 || m.local_rotations.size() != static_cast<size_t>(frames) * j * 4 ||
      m.translations.size() != static_cast<size_t>(frames) * 3) {
    throw MakeError(where, "mesh buffers disagree (", v, " vertices, ", j, " joints, ", frames, " frames)");
  }
  for (uint32_t f : m.faces) {
    if (f >= v) throw MakeError(where, "mesh face index ", f, " beyond ", v, " vertices");
  }
  for (uint8_t s : m.skin_joints) {
    if (s >= j) throw MakeError(where, "mesh skin joint ", int(s), " beyond ", j, " joints");
  }
  for (size_t k = 0; k < j; ++k) {
    if (k == 0 ? m.parents[k] != -1 : (m.parents[k] < 0 || m.parents[k] >= static_cast<int32_t>(k))) {
      throw MakeError(where, "mesh parent of joint ", k, " is ", m.parents[k], " (parents must precede children)");
    }
  }
}

void CheckClip(const ViewerClip& clip) {
  const std::string& where = clip.name.empty() ? std::string("viewer clip") : clip.name;
  if (clip.sequences.empty()) throw MakeError(where, "has no sequence to show");
  if (!(clip.fps > 0) || !std::isfinite(clip.fps)) throw MakeError(where, "fps must be > 0, got ", clip.fps);
  for (const ViewerSequence& s : clip.sequences) CheckSequence(s, where);
  const int64_t n = static_cast<int64_t>(clip.sequences.size());
  if (clip.reference < -1 || clip.reference >= n) {
    throw MakeError(where, "reference ", clip.reference, " is not one of the ", n, " sequences");
  }
  if (clip.reference >= 0) {
    const ViewerSequence& ref = clip.sequences[clip.reference];
    for (const ViewerSequence& s : clip.sequences) {
      if (s.num_frames != ref.num_frames) {
        throw MakeError(where, "sequence '", s.label, "' has ", s.num_frames, " frames, reference '", ref.label,
                        "' has ", ref.num_frames);
      }
    }
  }
  std::vector<bool> has_mesh(n, false);
  for (const ViewerMesh& m : clip.meshes) {
    CheckMesh(m, clip, where);
    if (has_mesh[m.sequence]) throw MakeError(where, "two meshes for sequence ", m.sequence);
    has_mesh[m.sequence] = true;
  }
}

nlohmann::json MeshJson(const ViewerMesh& m) {
  nlohmann::json j;
  j["sequence"] = m.sequence;
  j["vertices"] = Base64OfArray(m.rest_vertices);
  // Uint16 indices while they fit (the body's 6,044 vertices do): half the bytes of Uint32.
  if (m.rest_vertices.size() / 3 <= 65535) {
    std::vector<uint16_t> faces(m.faces.begin(), m.faces.end());
    j["faces"] = Base64OfArray(faces);
    j["face_index_bytes"] = 2;
  } else {
    j["faces"] = Base64OfArray(m.faces);
    j["face_index_bytes"] = 4;
  }
  j["skin_joints"] = Base64OfArray(m.skin_joints);
  j["skin_weights"] = Base64OfArray(m.skin_weights);
  j["rest_joints"] = Base64OfArray(m.rest_joints);
  j["parents"] = m.parents;
  j["rotations"] = Base64OfArray(m.local_rotations);
  j["translations"] = Base64OfArray(m.translations);
  return j;
}

nlohmann::json ClipJson(const ViewerClip& clip) {
  nlohmann::json j;
  j["name"] = clip.name;
  j["fps"] = clip.fps;
  int64_t frames = 0;
  for (const ViewerSequence& s : clip.sequences) frames = std::max(frames, s.num_frames);
  j["frames"] = frames;
  j["reference"] = clip.reference;
  std::vector<std::string> names(SmplJointNames().begin(), SmplJointNames().begin() + kNumBodyJoints);
  j["joint_names"] = names;
  std::vector<int64_t> parents(SmplParents().begin(), SmplParents().begin() + kNumBodyJoints);
  j["parents"] = parents;
  j["sequences"] = nlohmann::json::array();
  for (size_t i = 0; i < clip.sequences.size(); ++i) {
    const ViewerSequence& s = clip.sequences[i];
    nlohmann::json sj;
    sj["label"] = s.label;
    sj["color"] = s.color.empty() ? kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))] : s.color;
    sj["frames"] = s.num_frames;
    sj["joints"] = Base64OfArray(s.joints);
    sj["noise_variance"] =
        s.noise_variance.empty() ? nlohmann::json() : nlohmann::json(Base64OfArray(s.noise_variance));
    if (clip.reference >= 0 && static_cast<int64_t>(i) != clip.reference) {
      sj["error_mm"] = Base64OfArray(PerFrameJointErrorMm(s, clip.sequences[clip.reference]));
    } else {
      sj["error_mm"] = nullptr;
    }
    j["sequences"].push_back(std::move(sj));
  }
  j["meshes"] = nlohmann::json::array();
  for (const ViewerMesh& m : clip.meshes) j["meshes"].push_back(MeshJson(m));
  return j;
}

std::string EscapeHtml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// JSON inside <script>: '<', '>' and '&' can only occur inside JSON strings, where \u escapes
// mean the same characters, so no label can close the script element or open a comment.
std::string JsonForScript(const nlohmann::json& j) {
  const std::string text = j.dump(-1, ' ', /*ensure_ascii=*/false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<')
      out += "\\u003c";
    else if (c == '>')
      out += "\\u003e";
    else if (c == '&')
      out += "\\u0026";
    else
      out += c;
  }
  return out;
}

}  // namespace

std::vector<float> PerFrameJointErrorMm(const ViewerSequence& sequence, const ViewerSequence& reference) {
  if (sequence.num_frames != reference.num_frames) {
    throw MakeError("sequence '" + sequence.label + "'", sequence.num_frames, " frames, reference '", reference.label,
                    "' has ", reference.num_frames);
  }
  std::vector<float> error(sequence.num_frames, NAN);
  for (int64_t f = 0; f < sequence.num_frames; ++f) {
    double sum = 0;
    int count = 0;
    for (int64_t k = 0; k < kNumBodyJoints; ++k) {
      const float* a = &sequence.joints[(f * kNumBodyJoints + k) * 3];
      const float* b = &reference.joints[(f * kNumBodyJoints + k) * 3];
      if (!(std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]) && std::isfinite(b[0]) &&
            std::isfinite(b[1]) && std::isfinite(b[2]))) {
        continue;
      }
      const double dx = double(a[0]) - b[0], dy = double(a[1]) - b[1], dz = double(a[2]) - b[2];
      sum += std::sqrt(dx * dx + dy * dy + dz * dz);
      ++count;
    }
    if (count > 0) error[f] = static_cast<float>(1000.0 * sum / count);
  }
  return error;
}

std::string RenderViewerPage(const ViewerPage& page, const ViewerPageOptions& options) {
  if (page.clips.empty()) throw Error(page.title.empty() ? "viewer page" : page.title, "has no clip to show");
  for (const ViewerClip& clip : page.clips) CheckClip(clip);
  nlohmann::json data;
  data["title"] = page.title;
  data["autoplay"] = options.autoplay;
  data["canvas_height_px"] = options.canvas_height_px;
  data["clips"] = nlohmann::json::array();
  for (const ViewerClip& clip : page.clips) data["clips"].push_back(ClipJson(clip));

  std::string html;
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<title>" + EscapeHtml(page.title) + "</title>\n<style>\n";
  html += view_internal::ViewerCss();
  html += "</style>\n</head>\n<body>\n<h1>" + EscapeHtml(page.title) + "</h1>\n";
  for (const std::string& section : page.extra_html_sections) {
    html += "<section class=\"mdvae-section\">\n" + section + "\n</section>\n";
  }
  html += "<div id=\"mdvae-viewer\"></div>\n";
  html += "<script type=\"application/json\" id=\"mdvae-viewer-data\">" + JsonForScript(data) + "</script>\n";
  html += "<script>\n";
  html += view_internal::ThreeViewerJs();
  html += "\n</script>\n<script>\n";
  html += view_internal::ViewerJs();
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

void WriteViewerPage(const ViewerPage& page, const ViewerPageOptions& options, const std::string& path) {
  WriteFileAtomically(path, RenderViewerPage(page, options));
}

}  // namespace mdvae
