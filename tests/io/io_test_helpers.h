// Shared by the io tests: fixture paths and byte-level file helpers
// (ErrorOf comes from test_support.h).
#pragma once

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <string>

#include "test_support.h"

namespace mdvae::testing {

// tests/fixtures/npy/NAME, written by tests/fixtures/make_numpy_fixtures.py.
inline std::string NpyFixture(const std::string& name) {
  return SourceDir() + "/tests/fixtures/npy/" + name;
}

inline std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Writes `bytes` to a fresh temporary file called `name`; returns its path.
inline std::string WriteTemp(const std::string& name, const std::string& bytes) {
  const std::string path = TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

template <typename T>
T Load(const std::string& bytes, size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof(T));
  return v;
}

// Replaces the little-endian integer of sizeof(T) bytes at `offset`.
template <typename T>
void Store(std::string& bytes, size_t offset, T v) {
  std::memcpy(bytes.data() + offset, &v, sizeof(T));
}

}  // namespace mdvae::testing
