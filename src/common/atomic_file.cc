#include "common/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "common/error.h"

namespace mdvae {

AtomicFileWriter::AtomicFileWriter(const std::string& path)
    : path_(path), tmp_path_(path + ".tmp." + std::to_string(::getpid())) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::exists(parent)) {
    throw Error(path, "output folder '" + parent.string() + "' does not exist");
  }
  out_.open(tmp_path_, std::ios::binary | std::ios::trunc);
  if (!out_) throw Error(path, "cannot open for writing");
}

AtomicFileWriter::~AtomicFileWriter() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_path_.c_str());
  }
}

void AtomicFileWriter::Commit() {
  // The last buffered bytes reach the disk in flush() or close(): either can fail (a full
  // disk, a file-size limit), and errno says why right after the call that failed.
  int why = 0;
  if (!out_) {
    why = errno;  // an earlier write failed; errno still says why unless something reset it
  } else {
    errno = 0;
    out_.flush();
    if (!out_) why = errno;
  }
  out_.close();
  if (why == 0 && !out_) why = errno;
  if (!out_) {
    std::remove(tmp_path_.c_str());
    committed_ = true;
    throw Error(path_, std::string("write failed (") + (why != 0 ? std::strerror(why) : "disk full?") +
                           "); any previous file is unchanged");
  }
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    std::remove(tmp_path_.c_str());
    committed_ = true;
    throw Error(path_, "cannot rename temporary file into place");
  }
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, const std::string& bytes) {
  AtomicFileWriter writer(path);
  writer.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  writer.Commit();
}

std::string ReadFileToString(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "cannot open for reading (missing or unreadable)");
  // One allocation of the file's size and one read: copying through a stringstream grew its
  // buffer by doubling, and those copies and page faults were a third of a fresh process's
  // start-up on a 12 MB model. Pipes and files that grow while read go on in chunks.
  std::string data;
  std::error_code ec;
  const auto size = std::filesystem::is_regular_file(path, ec) ? std::filesystem::file_size(path, ec) : 0;
  if (!ec && size > 0) {
    data.resize(static_cast<size_t>(size));
    in.read(data.data(), static_cast<std::streamsize>(data.size()));
    data.resize(static_cast<size_t>(in.gcount()));
  }
  char chunk[1 << 16];
  while (in) {
    in.read(chunk, sizeof(chunk));
    data.append(chunk, static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) throw Error(path, "read failed");
  return data;
}

void CheckNotAnInput(const std::string& output, const std::initializer_list<std::string>& inputs) {
  std::error_code ec;
  for (const auto& input : inputs) {
    if (input.empty()) continue;
    if (std::filesystem::exists(output, ec) && std::filesystem::equivalent(output, input, ec)) {
      throw Error(output, "output would overwrite the input '" + input + "'");
    }
  }
}

int RemoveStaleTemporaries(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return 0;
  int removed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const size_t at = name.rfind(".tmp.");
    if (at == std::string::npos || at + 5 == name.size()) continue;
    const std::string digits = name.substr(at + 5);
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    // kill(pid, 0) probes without signalling: ESRCH means no such process.
    if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    if (std::filesystem::remove(entry.path(), ec)) ++removed;
  }
  return removed;
}

}  // namespace mdvae
