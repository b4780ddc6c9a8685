// Splitting one line of the project's own CSV files (manifest.csv, a study's cells and tuning
// table): plain comma-separated fields, no quoting (no field the project writes holds a comma);
// and the comma-separated lists of command-line flags.
#pragma once

#include <string>
#include <vector>

namespace mdvae {

// The fields of `line`, a trailing '\r' dropped from each (files edited on Windows), and a
// trailing comma giving a last empty field ("a,b," is three fields).
std::vector<std::string> SplitCsvLine(const std::string& line);

// The items of a comma-separated list given on the command line (--protocols, --methods,
// --test_dirs, --train_speeds), spaces and tabs around each trimmed, empty ones dropped:
// " a, ,b," gives a and b.
std::vector<std::string> SplitFlagList(const std::string& value);

}  // namespace mdvae
