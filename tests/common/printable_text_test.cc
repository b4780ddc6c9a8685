#include "common/printable_text.h"

#include <gtest/gtest.h>

#include "common/error.h"

namespace mdvae {
namespace {

size_t CodePoints(const std::string& s) {
  size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

TEST(PrintableText, EscapesControlAndInvalidBytesAndKeepsUtf8) {
  EXPECT_EQ(PrintableText("plain text", 100), "plain text");
  EXPECT_EQ(PrintableText(std::string("a\nb\tc\rd\0e", 9), 100), "a\\nb\\tc\\rd\\x00e");
  EXPECT_EQ(PrintableText("\x93NUMPY\x7f", 100), "\\x93NUMPY\\x7F");
  // Valid two- and three-byte UTF-8 stays; an overlong form, a lone continuation byte, a
  // surrogate and a truncated sequence are escaped byte by byte.
  EXPECT_EQ(PrintableText("caf\xC3\xA9 \xE2\x82\xAC", 100), "caf\xC3\xA9 \xE2\x82\xAC");
  EXPECT_EQ(PrintableText("\xC0\xAF", 100), "\\xC0\\xAF");
  EXPECT_EQ(PrintableText("\x80", 100), "\\x80");
  EXPECT_EQ(PrintableText("\xED\xA0\x80", 100), "\\xED\\xA0\\x80");
  EXPECT_EQ(PrintableText("\xE2\x82", 100), "\\xE2\\x82");
}

TEST(PrintableText, BoundsLongTextAndCountsWhatItDropped) {
  const std::string long_text(1000, 'x');
  const std::string out = PrintableText(long_text, 40);
  EXPECT_EQ(out, std::string(40, 'x') + "… and 960 more characters");
  // An escape counts the characters it prints and is never cut in half; the count is of
  // the input's characters left out.
  EXPECT_EQ(PrintableText("\x01\x02\x03", 10), "\\x01\\x02… and 1 more characters");
  EXPECT_EQ(PrintableTail("/very/long/path/take.bvh", 8), "…take.bvh");
  EXPECT_EQ(PrintableTail("short.bvh", 80), "short.bvh");
}

TEST(PrintableText, JoinBoundedNamesAFewAndCountsTheRest) {
  EXPECT_EQ(JoinBounded({}, 3), "");
  EXPECT_EQ(JoinBounded({"a", "b", "c"}, 3), "a, b, c");
  EXPECT_EQ(JoinBounded({"a", "b", "c", "d", "e"}, 2), "a, b, … and 3 more");
  EXPECT_EQ(JoinBounded({"a", "b"}, 0), "… and 2 more");
}

TEST(PrintableText, EveryErrorMessageIsOnePrintableBoundedLine) {
  const std::string binary = std::string("PK\x03\x04\xff\xfe\n", 7) + std::string(100000, '\x01');
  const Error e("data/take.npz", "unexpected bytes '" + binary + "'");
  const std::string what = e.what();
  EXPECT_EQ(what.rfind("data/take.npz: unexpected bytes 'PK\\x03\\x04\\xFF\\xFE\\n", 0), 0u) << what;
  EXPECT_EQ(what.find('\n'), std::string::npos);
  EXPECT_LE(CodePoints(what), kMaxErrorChars + 40);  // + the "… and N more characters" tail
  EXPECT_NE(what.find("more characters"), std::string::npos);
  // A huge path keeps its file name.
  const Error p(std::string(5000, 'd') + "/take.bvh", "truncated");
  EXPECT_NE(std::string(p.what()).find("/take.bvh: truncated"), std::string::npos);
  EXPECT_LE(CodePoints(p.what()), kMaxErrorChars + 40);
  // Ordinary messages are unchanged.
  EXPECT_STREQ(Error("x.npy", "bad shape").what(), "x.npy: bad shape");
  EXPECT_STREQ(MakeError("x.npy", "need ", 4, " bytes").what(), "x.npy: need 4 bytes");
}

}  // namespace
}  // namespace mdvae
