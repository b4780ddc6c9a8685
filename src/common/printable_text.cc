#include "common/printable_text.h"

#include <cstdint>
#include <cstdio>

namespace mdvae {
namespace {

// Length of the valid UTF-8 sequence of 2-4 bytes starting at s[i], or 0 (RFC 3629: no
// overlong forms, no surrogates, nothing above U+10FFFF).
size_t Utf8SequenceLength(const std::string& s, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<uint8_t>(s[k]); };
  const uint8_t b0 = byte(i);
  size_t n = 0;
  uint8_t lo = 0x80, hi = 0xBF;  // allowed range of the second byte
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    n = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    n = 3;
    if (b0 == 0xE0) lo = 0xA0;
    if (b0 == 0xED) hi = 0x9F;
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    n = 4;
    if (b0 == 0xF0) lo = 0x90;
    if (b0 == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (size_t k = 2; k < n; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return n;
}

// The printable pieces of `text`, one per character it will print as (an escape is one piece).
std::vector<std::string> PrintablePieces(const std::string& text) {
  std::vector<std::string> pieces;
  pieces.reserve(text.size());
  for (size_t i = 0; i < text.size();) {
    const uint8_t b = static_cast<uint8_t>(text[i]);
    if (b >= 0x20 && b < 0x7F) {
      pieces.emplace_back(1, text[i]);
      ++i;
      continue;
    }
    if (const size_t n = b >= 0x80 ? Utf8SequenceLength(text, i) : 0; n > 0) {
      pieces.push_back(text.substr(i, n));
      i += n;
      continue;
    }
    if (b == '\n') {
      pieces.emplace_back("\\n");
    } else if (b == '\r') {
      pieces.emplace_back("\\r");
    } else if (b == '\t') {
      pieces.emplace_back("\\t");
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02X", b);
      pieces.emplace_back(hex);
    }
    ++i;
  }
  return pieces;
}

std::string Concatenate(const std::vector<std::string>& pieces, size_t begin, size_t end) {
  std::string out;
  for (size_t k = begin; k < end; ++k) out += pieces[k];
  return out;
}

// The characters a piece prints as: an escape its length, a UTF-8 sequence one.
size_t PrintedWidth(const std::string& piece) {
  return static_cast<unsigned char>(piece[0]) >= 0x80 ? 1 : piece.size();
}

}  // namespace

std::string PrintableText(const std::string& text, size_t max_chars) {
  const std::vector<std::string> pieces = PrintablePieces(text);
  size_t width = 0, k = 0;
  for (; k < pieces.size() && width + PrintedWidth(pieces[k]) <= max_chars; ++k) width += PrintedWidth(pieces[k]);
  if (k == pieces.size()) return Concatenate(pieces, 0, k);
  return Concatenate(pieces, 0, k) + "… and " + std::to_string(pieces.size() - k) + " more characters";
}

std::string PrintableTail(const std::string& text, size_t max_chars) {
  const std::vector<std::string> pieces = PrintablePieces(text);
  size_t width = 0, k = pieces.size();
  for (; k > 0 && width + PrintedWidth(pieces[k - 1]) <= max_chars; --k) width += PrintedWidth(pieces[k - 1]);
  if (k == 0) return Concatenate(pieces, 0, pieces.size());
  return "…" + Concatenate(pieces, k, pieces.size());
}

std::string JoinBounded(const std::vector<std::string>& items, size_t max_items, const std::string& separator) {
  std::string out;
  const size_t shown = items.size() <= max_items ? items.size() : max_items;
  for (size_t k = 0; k < shown; ++k) out += (k == 0 ? "" : separator) + items[k];
  if (shown < items.size()) {
    out += (shown == 0 ? "" : separator) + "… and " + std::to_string(items.size() - shown) + " more";
  }
  return out;
}

}  // namespace mdvae
