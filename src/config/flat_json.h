// A minimal JSON reader/writer for FLAT objects whose values are numbers or
// strings: {"name": "cpu", "latent_dim": 48}. Enough for model configs; no
// JSON library is installed (nlohmann-json3-dev is absent), so this avoids a
// new dependency. Nested objects, arrays, true/false/null are rejected.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace mdvae {

struct FlatJsonValue {
  bool is_string = false;
  std::string text;     // the string's value (unescaped) when is_string
  double number = 0.0;  // the number's value otherwise
};

// Keys in file order. Throws mdvae::Error("<where>: ...") on malformed input
// or a repeated key.
using FlatJsonObject = std::vector<std::pair<std::string, FlatJsonValue>>;
FlatJsonObject ParseFlatJson(const std::string& text, const std::string& where);

// Pretty-printed, one key per line, numbers with full double precision
// (integers without a decimal point).
std::string WriteFlatJson(const FlatJsonObject& object);

}  // namespace mdvae
