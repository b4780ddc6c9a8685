// Reads the one Python str out of a pickled numpy object array (np.save with
// allow_pickle of array('female', dtype=object), as some AMASS files store
// gender). A small, safe interpreter of the pickle opcodes numpy emits for
// protocols 2-4: it builds inert values only, never imports or calls anything.
#pragma once

#include <string>

namespace mdvae {

// `pickle` is the data part of an '|O' .npy. Returns the str (UTF-8) of a
// 0-d or 1-element object array holding a str (or bytes), or a bare pickled
// str. Throws UnsupportedNpyError(where, ...) for anything else and
// Error(where, ...) for a truncated or corrupt pickle.
std::string ExtractPickledString(const std::string& pickle, const std::string& where);

}  // namespace mdvae
