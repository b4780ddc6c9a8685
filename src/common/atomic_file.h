// Writes that never leave a partial file and never overwrite an input by
// accident: data goes to "<path>.tmp.<pid>" and is renamed over <path> only
// on Commit(). A writer destroyed without Commit() removes its temporary.
#pragma once

#include <fstream>
#include <string>

namespace mdvae {

class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(const std::string& path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  std::ofstream& stream() { return out_; }
  const std::string& temporary_path() const { return tmp_path_; }
  // Flushes, checks the stream and renames; throws mdvae::Error on failure.
  void Commit();

 private:
  std::string path_;
  std::string tmp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

// Whole-file convenience wrapper over AtomicFileWriter.
void WriteFileAtomically(const std::string& path, const std::string& bytes);

// Removes the temporaries ("<name>.tmp.<pid>") in `dir` whose writer no longer runs: what a
// process killed in the middle of a write leaves behind. Returns how many it removed; a
// folder that does not exist has none. Why: a long run killed mid-checkpoint and resumed
// would otherwise collect them.
int RemoveStaleTemporaries(const std::string& dir);

// Reads a whole file; throws mdvae::Error("<path>: cannot open ...") if absent.
std::string ReadFileToString(const std::string& path);

// Throws if `output` names the same file as any of `inputs` (refuses to
// overwrite an input).
void CheckNotAnInput(const std::string& output, const std::initializer_list<std::string>& inputs);

}  // namespace mdvae
