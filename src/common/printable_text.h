// Text that is safe to print on one terminal line: every error message passes through here
// (common/error.h), so an input's raw bytes or a list of thousands of names never reaches
// the user's terminal as it is.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace mdvae {

// `text` with each byte that is not printable escaped: control characters as \n, \r, \t or
// \xNN, bytes that do not form valid UTF-8 as \xNN (valid UTF-8, e.g. a file name in
// another script, is kept). When the result has more than `max_chars` characters (code
// points, an escape counting as the characters it prints) it keeps the first ones and ends
// in "… and N more characters".
std::string PrintableText(const std::string& text, size_t max_chars);

// Like PrintableText, but keeps the *last* characters ("…" then the tail): for paths,
// whose file name is at the end.
std::string PrintableTail(const std::string& text, size_t max_chars);

// "a, b, c" for at most `max_items` items, else the first ones then ", … and N more".
std::string JoinBounded(const std::vector<std::string>& items, size_t max_items,
                        const std::string& separator = ", ");

}  // namespace mdvae
