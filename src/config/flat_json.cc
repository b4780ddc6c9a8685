#include "config/flat_json.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>

#include "common/error.h"

namespace mdvae {
namespace {

class Parser {
 public:
  Parser(const std::string& text, const std::string& where) : s_(text), where_(where) {}

  FlatJsonObject ParseObject() {
    FlatJsonObject out;
    std::set<std::string> seen;
    SkipSpace();
    Expect('{');
    SkipSpace();
    if (Peek() == '}') {
      ++pos_;
    } else {
      while (true) {
        SkipSpace();
        if (Peek() != '"') Fail("expected a string key");
        std::string key = ParseString();
        if (!seen.insert(key).second) Fail("repeated key '" + key + "'");
        SkipSpace();
        Expect(':');
        SkipSpace();
        out.emplace_back(key, ParseValue(key));
        SkipSpace();
        if (Peek() == ',') {
          ++pos_;
          continue;
        }
        Expect('}');
        break;
      }
    }
    SkipSpace();
    if (pos_ != s_.size()) Fail("unexpected text after the closing '}'");
    return out;
  }

 private:
  char Peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }

  [[noreturn]] void Fail(const std::string& what) const {
    int line = 1;
    for (size_t i = 0; i < pos_ && i < s_.size(); ++i) line += s_[i] == '\n';
    throw MakeError(where_, "malformed JSON at line ", line, ": ", what);
  }

  void Expect(char c) {
    if (Peek() != c) Fail(std::string("expected '") + c + "'");
    ++pos_;
  }

  void SkipSpace() {
    while (pos_ < s_.size() &&
           (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r')) {
      ++pos_;
    }
  }

  FlatJsonValue ParseValue(const std::string& key) {
    FlatJsonValue v;
    const char c = Peek();
    if (c == '"') {
      v.is_string = true;
      v.text = ParseString();
      return v;
    }
    if (c == '-' || (c >= '0' && c <= '9')) {
      v.number = ParseNumber();
      return v;
    }
    Fail("value of '" + key + "' must be a number or a string (flat objects only)");
  }

  double ParseNumber() {
    // JSON grammar: -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?
    const size_t start = pos_;
    auto digits = [&] {
      const size_t d0 = pos_;
      while (Peek() >= '0' && Peek() <= '9') ++pos_;
      if (pos_ == d0) Fail("bad number");
    };
    if (Peek() == '-') ++pos_;
    digits();
    if (Peek() == '.') {
      ++pos_;
      digits();
    }
    if (Peek() == 'e' || Peek() == 'E') {
      ++pos_;
      if (Peek() == '+' || Peek() == '-') ++pos_;
      digits();
    }
    return std::strtod(s_.substr(start, pos_ - start).c_str(), nullptr);
  }

  std::string ParseString() {
    Expect('"');
    std::string out;
    while (true) {
      if (pos_ >= s_.size()) Fail("unterminated string");
      const char c = s_[pos_++];
      if (c == '"') break;
      if (static_cast<unsigned char>(c) < 0x20) Fail("control character in string");
      if (c != '\\') {
        out += c;
        continue;
      }
      if (pos_ >= s_.size()) Fail("unterminated string");
      const char e = s_[pos_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          if (pos_ + 4 > s_.size()) Fail("bad \\u escape");
          const std::string hex = s_.substr(pos_, 4);
          char* end = nullptr;
          const long code = std::strtol(hex.c_str(), &end, 16);
          if (end != hex.c_str() + 4) Fail("bad \\u escape");
          pos_ += 4;
          // UTF-8 encode (basic multilingual plane; surrogate pairs not needed for configs).
          if (code < 0x80) {
            out += static_cast<char>(code);
          } else if (code < 0x800) {
            out += static_cast<char>(0xC0 | (code >> 6));
            out += static_cast<char>(0x80 | (code & 0x3F));
          } else {
            out += static_cast<char>(0xE0 | (code >> 12));
            out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (code & 0x3F));
          }
          break;
        }
        default: Fail(std::string("bad escape '\\") + e + "'");
      }
    }
    return out;
  }

  const std::string& s_;
  const std::string& where_;
  size_t pos_ = 0;
};

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string FormatNumber(double x) {
  char buf[40];
  if (std::isfinite(x) && x == std::round(x) && std::fabs(x) < 1e15) {
    std::snprintf(buf, sizeof(buf), "%.0f", x);
  } else {
    std::snprintf(buf, sizeof(buf), "%.17g", x);
  }
  return buf;
}

}  // namespace

FlatJsonObject ParseFlatJson(const std::string& text, const std::string& where) {
  return Parser(text, where).ParseObject();
}

std::string WriteFlatJson(const FlatJsonObject& object) {
  std::ostringstream out;
  out << "{\n";
  for (size_t i = 0; i < object.size(); ++i) {
    const auto& [key, value] = object[i];
    out << "  " << Quote(key) << ": "
        << (value.is_string ? Quote(value.text) : FormatNumber(value.number))
        << (i + 1 < object.size() ? ",\n" : "\n");
  }
  out << "}\n";
  return out.str();
}

}  // namespace mdvae
