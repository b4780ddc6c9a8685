#include "io/npy_header.h"

#include <cstring>
#include <limits>
#include <memory>

namespace mdvae {
namespace {

// A Python literal as it can appear in an npy header dict.
struct PyLiteral {
  enum Kind { kString, kInt, kTrue, kFalse, kNone, kSequence } kind = kNone;
  std::string text;
  int64_t value = 0;
  std::vector<PyLiteral> items;
  bool is_list = false;  // '[...]' rather than '(...)'
};

// Recursive-descent reader over the header text; every failure is one
// "malformed header" message naming the column.
class HeaderDictParser {
 public:
  HeaderDictParser(const std::string& text, const std::string& where)
      : s_(text), where_(where) {}

  std::vector<std::pair<std::string, PyLiteral>> ParseDict() {
    std::vector<std::pair<std::string, PyLiteral>> entries;
    SkipSpace();
    Expect('{');
    while (true) {
      SkipSpace();
      if (Peek() == '}') break;
      PyLiteral key = ParseValue(0);
      if (key.kind != PyLiteral::kString) Fail("dict key is not a string");
      SkipSpace();
      Expect(':');
      PyLiteral value = ParseValue(0);
      entries.emplace_back(key.text, std::move(value));
      SkipSpace();
      if (Peek() == ',') {
        ++pos_;
        continue;
      }
      if (Peek() != '}') Fail("expected ',' or '}'");
    }
    ++pos_;  // '}'
    SkipSpace();
    if (pos_ != s_.size()) Fail("text after the closing '}'");
    return entries;
  }

 private:
  char Peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }
  void SkipSpace() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\n' || s_[pos_] == '\t' ||
                                s_[pos_] == '\r'))
      ++pos_;
  }
  [[noreturn]] void Fail(const std::string& what) const {
    throw MakeError(where_, "malformed npy header (", what, " at column ", pos_, "): ", Printable());
  }
  std::string Printable() const {
    std::string out;
    for (char c : s_.substr(0, 120)) out += (c >= 32 && c < 127) ? c : '?';
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
  }
  void Expect(char c) {
    if (Peek() != c) Fail(std::string("expected '") + c + "'");
    ++pos_;
  }

  PyLiteral ParseValue(int depth) {
    if (depth > 8) Fail("nesting too deep");
    SkipSpace();
    PyLiteral v;
    const char c = Peek();
    if (c == '\'' || c == '"') {
      ++pos_;
      v.kind = PyLiteral::kString;
      while (Peek() != c) {
        if (pos_ >= s_.size()) Fail("unterminated string");
        if (s_[pos_] == '\\') Fail("escapes in strings are not supported");
        v.text += s_[pos_++];
      }
      ++pos_;
    } else if (c == '(' || c == '[') {
      const char close = c == '(' ? ')' : ']';
      v.kind = PyLiteral::kSequence;
      v.is_list = c == '[';
      ++pos_;
      while (true) {
        SkipSpace();
        if (Peek() == close) break;
        v.items.push_back(ParseValue(depth + 1));
        SkipSpace();
        if (Peek() == ',') {
          ++pos_;
          continue;
        }
        if (Peek() != close) Fail(std::string("expected ',' or '") + close + "'");
      }
      ++pos_;
    } else if (c >= '0' && c <= '9') {
      v.kind = PyLiteral::kInt;
      // Shapes larger than this are refused later anyway; stop before overflow.
      constexpr int64_t kMax = std::numeric_limits<int64_t>::max() / 10 - 9;
      while (Peek() >= '0' && Peek() <= '9') {
        if (v.value > kMax) Fail("integer too large");
        v.value = v.value * 10 + (s_[pos_++] - '0');
      }
      if (Peek() == 'L') ++pos_;  // Python 2 long suffix
    } else if (s_.compare(pos_, 4, "True") == 0) {
      v.kind = PyLiteral::kTrue;
      pos_ += 4;
    } else if (s_.compare(pos_, 5, "False") == 0) {
      v.kind = PyLiteral::kFalse;
      pos_ += 5;
    } else if (s_.compare(pos_, 4, "None") == 0) {
      v.kind = PyLiteral::kNone;
      pos_ += 4;
    } else {
      Fail("unexpected character");
    }
    return v;
  }

  const std::string& s_;
  const std::string& where_;
  size_t pos_ = 0;
};

uint32_t ReadLittleEndian(std::string_view bytes, size_t at, int n) {
  uint32_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(bytes[at + i]);
  return v;
}

}  // namespace

NpyHeader ParseNpyHeader(std::string_view bytes, const std::string& where) {
  if (bytes.size() < kNpyMagicSize || std::memcmp(bytes.data(), kNpyMagic, kNpyMagicSize) != 0) {
    throw Error(where, "not a .npy file (wrong magic, expected \\x93NUMPY)");
  }
  if (bytes.size() < 10) throw Error(where, "truncated npy header (file ends after the magic)");
  NpyHeader header;
  header.major_version = static_cast<uint8_t>(bytes[6]);
  const int minor = static_cast<uint8_t>(bytes[7]);
  if (header.major_version < 1 || header.major_version > 3) {
    throw MakeError(where, "unsupported npy format version ", header.major_version, ".", minor);
  }
  const int length_bytes = header.major_version == 1 ? 2 : 4;
  if (bytes.size() < 8u + length_bytes) throw Error(where, "truncated npy header length");
  const uint64_t header_len = ReadLittleEndian(bytes, 8, length_bytes);
  const uint64_t offset = 8 + length_bytes + header_len;
  if (offset > bytes.size()) {
    throw MakeError(where, "truncated npy header (declares ", header_len, " bytes, file has ",
                    bytes.size() - 8 - length_bytes, ")");
  }
  header.data_offset = static_cast<size_t>(offset);
  const std::string text(bytes.substr(8 + length_bytes, header_len));

  HeaderDictParser parser(text, where);
  bool have_descr = false, have_order = false, have_shape = false;
  for (const auto& [key, value] : parser.ParseDict()) {
    if (key == "descr") {
      have_descr = true;
      if (value.kind == PyLiteral::kSequence) {
        throw UnsupportedNpyError(where, "unsupported dtype (structured array)");
      }
      if (value.kind != PyLiteral::kString) throw Error(where, "malformed npy header ('descr' is not a string)");
      header.descr = value.text;
    } else if (key == "fortran_order") {
      have_order = true;
      if (value.kind != PyLiteral::kTrue && value.kind != PyLiteral::kFalse) {
        throw Error(where, "malformed npy header ('fortran_order' is not True or False)");
      }
      header.fortran_order = value.kind == PyLiteral::kTrue;
    } else if (key == "shape") {
      have_shape = true;
      if (value.kind != PyLiteral::kSequence || value.is_list) {
        throw Error(where, "malformed npy header ('shape' is not a tuple)");
      }
      for (const auto& d : value.items) {
        if (d.kind != PyLiteral::kInt) throw Error(where, "malformed npy header ('shape' holds a non-integer)");
        header.shape.push_back(d.value);
      }
    } else {
      throw Error(where, "malformed npy header (unexpected key '" + key + "')");
    }
  }
  if (!have_descr || !have_order || !have_shape) {
    throw Error(where, std::string("malformed npy header (missing '") +
                           (!have_descr ? "descr" : !have_order ? "fortran_order" : "shape") + "')");
  }
  return header;
}

std::string ShapeRepr(const std::vector<int64_t>& shape) {
  std::string out = "(";
  for (size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) out += ", ";
    out += std::to_string(shape[i]);
  }
  if (shape.size() == 1) out += ",";
  return out + ")";
}

std::string FormatNpyHeader(const std::string& descr, bool fortran_order,
                            const std::vector<int64_t>& shape) {
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': " +
                     (fortran_order ? "True" : "False") + ", 'shape': " + ShapeRepr(shape) + ", }";
  // numpy >= 1.23 leaves room to grow the first (C order) axis in place.
  constexpr size_t kGrowthAxisMaxDigits = 21;
  if (!shape.empty()) {
    const size_t digits = std::to_string(fortran_order ? shape.back() : shape.front()).size();
    if (digits < kGrowthAxisMaxDigits) dict.append(kGrowthAxisMaxDigits - digits, ' ');
  }
  constexpr size_t kAlign = 64;
  size_t length_bytes = 2;
  int version = 1;
  size_t hlen = dict.size() + 1;  // + '\n'
  size_t pad = kAlign - (8 + length_bytes + hlen) % kAlign;
  if (hlen + pad > 0xFFFF) {
    version = 2;
    length_bytes = 4;
    pad = kAlign - (8 + length_bytes + hlen) % kAlign;
  }
  const uint32_t total = static_cast<uint32_t>(hlen + pad);
  std::string out(kNpyMagic, kNpyMagicSize);
  out += static_cast<char>(version);
  out += '\0';
  for (size_t i = 0; i < length_bytes; ++i) out += static_cast<char>((total >> (8 * i)) & 0xFF);
  out += dict;
  out.append(pad, ' ');
  out += '\n';
  return out;
}

}  // namespace mdvae
