// mdvae view: one self-contained HTML page (docs/viewer.md) that plays the given motions
// overlaid in 3D, with each one's per-frame error against a reference under the view.
#include <gflags/gflags.h>

#include <filesystem>
#include <iostream>
#include <sstream>

#include "command.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common_flags.h"
#include "view/clip_from_files.h"
#include "view/viewer_page.h"

DEFINE_string(view_reference, "",
              "view: the sequence the others' per-frame error is measured against: a 0-based index, a label, "
              "or 'none' (default: the ground truth, else the first sequence)");
DEFINE_string(view_labels, "", "view: comma-separated legend labels, one per input file (default: from file names)");
DEFINE_bool(view_mesh, false, "view: also show the body mesh of the first sequence with body parameters");
DEFINE_double(view_fps, 0, "view: playback rate (0: the files' fps, else 30)");
DEFINE_string(view_title, "", "view: the page title (default: the clip's name)");
DEFINE_bool(view_autoplay, false, "view: start playing when the page opens");

namespace mdvae::app {
namespace {
std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> parts;
  if (text.empty()) return parts;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) parts.push_back(part);
  if (text.back() == ',') parts.push_back("");
  return parts;
}
}  // namespace

MDVAE_COMMAND(view, "view", "MOTION.npz... -o VIEW.html [--view_reference K] [--view_labels a,b] [--view_mesh]",
              "Write a self-contained HTML page that plays motions overlaid, with per-frame errors") {
  const std::string out = RequireOutputFlag("view");
  if (args.empty()) throw Error("view", "no input file given");
  for (const std::string& in : args) CheckNotAnInput(out, {in});
  if (FLAGS_view_fps < 0) throw MakeError("--view_fps", "must be >= 0, got ", FLAGS_view_fps);
  ClipFromFilesOptions options;
  options.labels = SplitCommas(FLAGS_view_labels);
  if (!options.labels.empty() && options.labels.size() != args.size()) {
    throw MakeError("--view_labels", options.labels.size(), " label(s) for ", args.size(), " input file(s)");
  }
  options.reference = FLAGS_view_reference;
  options.fps = FLAGS_view_fps;
  options.mesh = FLAGS_view_mesh;
  // The body is needed only for takes without joints and for the mesh; read it then.
  options.body_path = FLAGS_body;
  ViewerPage page;
  try {
    page.clips.push_back(ViewerClipFromFiles(args, options));
  } catch (const Error& e) {
    const std::string what = e.what();
    // The library names a bad reference "reference: ..."; the user typed --view_reference.
    if (what.rfind("reference: ", 0) == 0) throw Error("--view_reference", what.substr(11));
    throw;
  }
  const ViewerClip& clip = page.clips[0];
  page.title = FLAGS_view_title.empty() ? clip.name : FLAGS_view_title;
  ViewerPageOptions page_options;
  page_options.autoplay = FLAGS_view_autoplay;
  WriteViewerPage(page, page_options, out);
  std::string labels;
  for (const ViewerSequence& s : clip.sequences) labels += (labels.empty() ? "" : ", ") + s.label;
  std::cout << "view: " << clip.sequences.size() << " sequence(s) (" << labels << "), "
            << clip.sequences[0].num_frames << " frames at " << clip.fps << " fps, reference "
            << (clip.reference >= 0 ? clip.sequences[clip.reference].label : std::string("none"))
            << (clip.meshes.empty() ? "" : ", mesh") << " -> " << out << " ("
            << std::filesystem::file_size(out) / 1024 << " KiB)\n";
  return 0;
}

}  // namespace mdvae::app
