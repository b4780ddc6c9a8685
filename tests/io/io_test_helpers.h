// Shared by the io tests: fixture paths and byte-level file helpers
// (ErrorOf comes from test_support.h).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <string>

#include "io/npy.h"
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

// Damages the .npz at `path` where it stores `array` (an entry written stored, so that its
// bytes appear in the file as they are): the lowest bit of the array's last element flipped, a
// double moved by one unit in the last place, so that only the entry's CRC-32 shows it.
// Found by the bytes of its last row (or the last 24), from the end; false if absent.
inline bool DamageLastElement(const std::string& path, const NpyArray& array) {
  const size_t item = DTypeItemSize(array.dtype), tail = std::min<size_t>(array.data.size(), 24);
  if (item == 0 || tail < item) return false;
  std::string bytes = ReadBytes(path);
  const std::string pattern(array.data.end() - static_cast<std::ptrdiff_t>(tail), array.data.end());
  const size_t at = bytes.rfind(pattern);
  if (at == std::string::npos) return false;
  bytes[at + tail - item] = static_cast<char>(bytes[at + tail - item] ^ 1);  // little-endian: the lowest byte
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return true;
}

}  // namespace mdvae::testing
