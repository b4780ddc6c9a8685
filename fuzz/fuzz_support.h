// What every fuzz target checks besides the sanitizers: a parser either succeeds or throws
// mdvae::Error, and that error is one printable, bounded line (common/error.h). Any other
// exception escapes LLVMFuzzerTestOneInput, which libFuzzer reports as a crash, because the
// command-line program would print it without naming the file.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.h"

namespace mdvae::fuzz {

// Aborts (a finding) unless `message` is a line a user can read: non-empty, no control
// bytes, at most kMaxErrorChars characters plus the room an ellipsis and escapes take.
inline void CheckErrorLine(const char* message) {
  const std::string m = message;
  bool ok = !m.empty() && m.size() <= 4 * kMaxErrorChars;
  for (const unsigned char c : m) ok = ok && c >= 0x20 && c != 0x7f;
  if (!ok) {
    std::fprintf(stderr, "unusable error line (%zu bytes): %s\n", m.size(), message);
    std::abort();
  }
}

// Runs one parse; an mdvae::Error is the expected answer to bad input.
template <typename F>
void ExpectParsedOrError(F&& parse) {
  try {
    parse();
  } catch (const Error& e) {
    CheckErrorLine(e.what());
  }
}

// The bytes as a file for the readers that take a path: one per process and name, rewritten
// on each input (the fuzzers run one input at a time).
inline std::string WriteInputFile(const uint8_t* data, size_t size, const std::string& name) {
  const char* tmp = std::getenv("TMPDIR");
  const std::filesystem::path dir = std::filesystem::path(tmp ? tmp : "/tmp") /
                                    ("mdvae-fuzz-" + std::to_string(::getpid()));
  const std::filesystem::path file = dir / name;
  std::filesystem::create_directories(file.parent_path());
  const std::string path = file.string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace mdvae::fuzz
