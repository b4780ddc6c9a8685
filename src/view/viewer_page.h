// The motion viewer page: one self-contained HTML file (three.js, the viewer's script and style,
// and the motions, all inline; it opens offline from file://) that shows one or more clips, each
// as several joint sequences overlaid in 3D (ground truth, noisy input, each method), with
// play/pause, a frame scrubber, an orbit camera, a floor grid, a legend, the per-frame error of
// each sequence against a reference drawn under the 3D view (click to seek), and on hover a
// joint's name and, where the sequence has one, its predicted noise variance at that frame.
// docs/viewer.md describes the page, its data block and its sizes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mdvae {

// One motion: 22 body joints (SMPL 0..21) per frame, world frame (metres, z up).
struct ViewerSequence {
  std::string label;  // legend text, e.g. "ground truth", "regression"
  std::string color;  // "#rrggbb"; empty: the page's palette by position
  int64_t num_frames = 0;
  std::vector<float> joints;          // [num_frames,22,3] C order; NaN = joint not seen that frame
  std::vector<float> noise_variance;  // [num_frames,22] m^2 (denoise outputs), or empty
};

// The body mesh of one sequence, skinned in the browser by three.js's SkinnedMesh (linear blend
// skinning on the shaped rest mesh; pose blend shapes are left out). Why this encoding: the rest
// mesh, faces and weights of the 6,044-vertex body cost a fixed 0.35 MB in the page (base64) and
// each frame only 24 rotations and a translation (0.5 KB), where baked float vertices would cost
// 97 KB a frame (18 MB for a 185-frame clip).
struct ViewerMesh {
  int64_t sequence = -1;               // index of the sequence in the clip whose body this is
  std::vector<float> rest_vertices;    // [V,3] template + shape blend shapes of the betas, body frame
  std::vector<uint32_t> faces;         // [F,3]
  std::vector<uint8_t> skin_joints;    // [V,4] joint indices of the 4 largest weights
  std::vector<float> skin_weights;     // [V,4] those weights, renormalised to sum 1
  std::vector<float> rest_joints;      // [J,3] joints of the shaped rest mesh
  std::vector<int32_t> parents;        // [J], parents[0] = -1
  std::vector<float> local_rotations;  // [num_frames,J,4] quaternions (x, y, z, w), parent frame
  std::vector<float> translations;     // [num_frames,3] metres, added to the root joint
};

// Sequences that play together (frame i of each at time i / fps).
struct ViewerClip {
  std::string name;  // the clip selector's entry (and the heading)
  double fps = 30.0;
  std::vector<ViewerSequence> sequences;
  // Index of the sequence the others' per-frame error is measured against; -1: no error curve.
  // With a reference every sequence must have its frame count.
  int64_t reference = -1;
  std::vector<ViewerMesh> meshes;  // at most one per sequence
};

struct ViewerPage {
  std::string title;
  // Raw HTML placed above the viewer in this order (e.g. a results table, SVG plots); the
  // caller's own markup, written as given.
  std::vector<std::string> extra_html_sections;
  std::vector<ViewerClip> clips;  // a selector switches between them when there are several
};

struct ViewerPageOptions {
  bool autoplay = false;  // start playing when the page opens
  int64_t canvas_height_px = 520;
};

// Per-frame mean joint position error of `sequence` against `reference` in millimetres
// (MPJPE over the joints finite in both; NaN for a frame with none). Throws mdvae::Error when
// the frame counts differ.
std::vector<float> PerFrameJointErrorMm(const ViewerSequence& sequence, const ViewerSequence& reference);

// The page as one HTML string. Throws mdvae::Error("<clip name>: <problem>") for a clip
// without sequences, a sequence whose buffers do not match num_frames, a sequence with no
// finite joint, a reference out of range or with another frame count than a sequence, a colour
// that is not #rrggbb, a mesh whose buffers disagree, or fps <= 0; and for a page with no clip.
std::string RenderViewerPage(const ViewerPage& page, const ViewerPageOptions& options = {});

// RenderViewerPage written atomically to `path` (common/atomic_file.h): a failed check leaves
// no file, never a partial one.
void WriteViewerPage(const ViewerPage& page, const ViewerPageOptions& options, const std::string& path);

}  // namespace mdvae
