// mdvae::Error: the one exception type for bad input and failed I/O.
// Its message is a single line that names the file (or flag) and the problem,
// e.g. "data/x.npz: entry 'poses.npy' is truncated (need 4096 bytes, have 100)".
// The command-line program prints it and exits non-zero. Every message is made printable
// and bounded here (common/printable_text.h): bytes of the input that are not text are
// escaped, and a message stays within about kMaxErrorChars characters, so no input can
// flood the terminal through an error.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

#include "common/printable_text.h"

namespace mdvae {

inline constexpr size_t kMaxErrorChars = 300;
inline constexpr size_t kMaxErrorWhereChars = 160;  // a path keeps its tail (the file name)

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(PrintableText(message, kMaxErrorChars)) {}
  // "<where>: <what>"
  Error(const std::string& where, const std::string& what) : std::runtime_error(Join(where, what)) {}

 private:
  static std::string Join(const std::string& where, const std::string& what) {
    const std::string w = PrintableTail(where, kMaxErrorWhereChars);
    const size_t used = (where.size() < kMaxErrorWhereChars ? where.size() : kMaxErrorWhereChars) + 2;
    return w + ": " + PrintableText(what, kMaxErrorChars - used);
  }
};

// Builds a message from streamable parts: throw MakeError(path, "bad shape ", n);
template <typename... Parts>
Error MakeError(const std::string& where, const Parts&... parts) {
  std::ostringstream out;
  (out << ... << parts);
  return Error(where, out.str());
}

}  // namespace mdvae
