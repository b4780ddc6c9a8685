// The .npy header: magic, version, and the Python-literal dict
// {'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }.
// Parsing is strict about structure (a malformed header is an error) and
// leaves dtype interpretation to npy.cc.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"

namespace mdvae {

// Thrown for content this reader does not support (a dtype, a pickled
// object that is not a str). Npz defers these to Get(key) so that one exotic
// entry does not make a whole archive unreadable.
class UnsupportedNpyError : public Error {
 public:
  using Error::Error;
};

inline constexpr char kNpyMagic[] = "\x93NUMPY";
inline constexpr size_t kNpyMagicSize = 6;

struct NpyHeader {
  int major_version = 1;
  std::string descr;            // e.g. "<f4"; a structured dtype is rejected as unsupported
  bool fortran_order = false;
  std::vector<int64_t> shape;   // {} for 0-d
  size_t data_offset = 0;       // first byte of the array data
};

// Parses magic + version + header dict of `bytes`; throws Error(where, ...).
NpyHeader ParseNpyHeader(std::string_view bytes, const std::string& where);

// The exact bytes numpy 1.24 writes before the data (magic, version 1.0 or
// 2.0 when the dict is too long for a 2-byte length, dict, padding, '\n').
std::string FormatNpyHeader(const std::string& descr, bool fortran_order,
                            const std::vector<int64_t>& shape);

// Python's repr of a shape tuple: "()", "(3,)", "(3, 4)".
std::string ShapeRepr(const std::vector<int64_t>& shape);

}  // namespace mdvae
