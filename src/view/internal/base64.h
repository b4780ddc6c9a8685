// Base64 (RFC 4648, with padding) of raw bytes: how the viewer page carries its number arrays
// (little-endian typed arrays the browser reads with one atob and no parsing per number).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mdvae::view_internal {

std::string Base64Encode(const uint8_t* bytes, size_t size);
// Throws mdvae::Error("base64: ...") for a character outside the alphabet or a bad length.
std::vector<uint8_t> Base64Decode(const std::string& text);

// The bytes of a float/int array as the browser's typed arrays read them (little-endian).
template <typename T>
std::string Base64OfArray(const std::vector<T>& values) {
  static_assert(sizeof(T) == 1 || sizeof(T) == 2 || sizeof(T) == 4, "typed-array element");
  return Base64Encode(reinterpret_cast<const uint8_t*>(values.data()), values.size() * sizeof(T));
}

}  // namespace mdvae::view_internal
