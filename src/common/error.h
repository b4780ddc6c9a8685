// mdvae::Error: the one exception type for bad input and failed I/O.
// Its message is a single line that names the file (or flag) and the problem,
// e.g. "data/x.npz: entry 'poses.npy' is truncated (need 4096 bytes, have 100)".
// The command-line program prints it and exits non-zero.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace mdvae {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
  // "<where>: <what>"
  Error(const std::string& where, const std::string& what)
      : std::runtime_error(where + ": " + what) {}
};

// Builds a message from streamable parts: throw MakeError(path, "bad shape ", n);
template <typename... Parts>
Error MakeError(const std::string& where, const Parts&... parts) {
  std::ostringstream out;
  (out << ... << parts);
  return Error(where, out.str());
}

}  // namespace mdvae
