// The files the viewer page inlines, embedded at build time: CMake turns them into
// viewer_assets.cc in the build folder (cmake/embed_text_files.cmake), so the program needs no
// data file at run time and a page never depends on where the program was installed.
#pragma once

namespace mdvae::view_internal {

const char* ThreeViewerJs();  // third_party/three/three-viewer.min.js (defines the global THREE)
const char* ViewerJs();       // src/view/assets/viewer.js
const char* ViewerCss();      // src/view/assets/viewer.css

}  // namespace mdvae::view_internal
