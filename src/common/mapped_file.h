// A file's bytes mapped read-only into memory, for readers that parse a large file once: the
// kernel maps its page-cache pages in place (MAP_POPULATE: at once, not one fault per page),
// where reading it into a buffer copies every byte into freshly faulted memory. A model's
// weights are then copied once, into the arrays that use them (docs/denoising.md "Runtime").
// Files that cannot be mapped (pipes, empty files, other platforms) are read into memory.
#pragma once

#include <string>
#include <string_view>

namespace mdvae {

class MappedFile {
 public:
  // Throws mdvae::Error("<path>: cannot open for reading (missing or unreadable)") as
  // ReadFileToString does.
  // populate = false maps the pages lazily: a reader that touches a few of a large file's
  // pages (an archive's directory, io/npz_rows.h) faults in only those.
  explicit MappedFile(const std::string& path, bool populate = true);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  // Valid while this object lives. The file must not be truncated meanwhile (the project's
  // outputs replace files by renaming, which leaves a mapping of the old file intact).
  std::string_view bytes() const { return view_; }

 private:
  void* map_ = nullptr;
  size_t size_ = 0;
  std::string owned_;  // the fallback's copy
  std::string_view view_;
};

}  // namespace mdvae
