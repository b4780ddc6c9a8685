// mdvae view: one self-contained HTML page (docs/viewer.md) that plays the given motions
// overlaid in 3D, with each one's per-frame error against a reference under the view.
#include <gflags/gflags.h>

#include <filesystem>
#include <iostream>

#include "command.h"
#include "common/atomic_file.h"
#include "common/csv_line.h"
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
DEFINE_bool(view_clips, false,
            "view: each argument is one clip, its files joined by commas (the page's selector switches clips)");

namespace mdvae::app {
namespace {
// The input files of each clip: all arguments as one clip, or (--view_clips) one per argument.
std::vector<std::vector<std::string>> ClipInputs(const std::vector<std::string>& args) {
  if (args.empty()) throw Error("view", "no input file given");
  if (!FLAGS_view_clips) return {args};
  std::vector<std::vector<std::string>> clips;
  for (const std::string& arg : args) {
    clips.push_back(SplitCsvLine(arg));
    for (const std::string& file : clips.back()) {
      if (file.empty()) throw Error(arg, "a clip's list of files has an empty name");
    }
  }
  return clips;
}
}  // namespace

MDVAE_COMMAND(view, "view",
              "MOTION.npz... -o VIEW.html [--view_reference K] [--view_labels a,b] [--view_mesh] "
              "[--view_clips A.npz,B.npz C.npz,D.npz]",
              "Write a self-contained HTML page that plays motions overlaid, with per-frame errors") {
  const std::string out = RequireOutputFlag("view");
  const std::vector<std::vector<std::string>> clip_inputs = ClipInputs(args);
  for (const auto& files : clip_inputs) {
    for (const std::string& in : files) CheckNotAnInput(out, {in});
  }
  if (FLAGS_view_fps < 0) throw MakeError("--view_fps", "must be >= 0, got ", FLAGS_view_fps);
  ClipFromFilesOptions options;
  options.labels = SplitCsvLine(FLAGS_view_labels);
  options.reference = FLAGS_view_reference;
  options.fps = FLAGS_view_fps;
  options.mesh = FLAGS_view_mesh;
  options.body_path = FLAGS_body;  // read only for takes without joints and for the mesh
  options.reference_name = "--view_reference";
  options.labels_name = "--view_labels";
  // Every clip is read and checked before the page is written: a bad input leaves no page.
  ViewerPage page;
  for (const auto& files : clip_inputs) page.clips.push_back(ViewerClipFromFiles(files, options));
  page.title = !FLAGS_view_title.empty() ? FLAGS_view_title
               : page.clips.size() == 1  ? page.clips[0].name
                                         : std::to_string(page.clips.size()) + " clips";
  ViewerPageOptions page_options;
  page_options.autoplay = FLAGS_view_autoplay;
  WriteViewerPage(page, page_options, out);
  for (const ViewerClip& clip : page.clips) {
    std::string labels;
    for (const ViewerSequence& s : clip.sequences) labels += (labels.empty() ? "" : ", ") + s.label;
    std::cout << "view: " << clip.name << ": " << clip.sequences.size() << " sequence(s) (" << labels << "), "
              << clip.sequences[0].num_frames << " frames at " << clip.fps << " fps, reference "
              << (clip.reference >= 0 ? clip.sequences[clip.reference].label : std::string("none"))
              << (clip.meshes.empty() ? "" : ", mesh") << "\n";
  }
  std::cout << "view: " << page.clips.size() << " clip(s) -> " << out << " (" << std::filesystem::file_size(out) / 1024
            << " KiB)\n";
  return 0;
}

}  // namespace mdvae::app
