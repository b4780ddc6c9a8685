// Runs the built `mdvae` program as a user would and captures what it prints.
#pragma once

#include <string>
#include <vector>

namespace mdvae::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
  // Non-empty lines of stderr that are not glog's INFO/WARNING chatter.
  std::vector<std::string> ErrorLines() const;
};

// args are shell-quoted here; cwd is the repository root.
CliResult RunMdvae(const std::vector<std::string>& args);

// Runs a bash script (cwd the repository root) in which $MDVAE is the built program: for
// faults that need the shell (resource limits, concurrent or killed processes).
CliResult RunShell(const std::string& script);

// Expects a non-zero exit and exactly one error line containing every one of `parts`
// (typically the file and the problem).
void ExpectOneErrorLine(const CliResult& r, const std::vector<std::string>& parts);

void WriteText(const std::string& path, const std::string& text);

// Files in `dir` named like an atomic write's temporary ("<name>.tmp.<pid>").
int TemporaryFilesIn(const std::string& dir);

}  // namespace mdvae::testing
