#include "apps/cli_runner.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_support.h"

namespace mdvae::testing {
namespace {

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::vector<std::string> CliResult::ErrorLines() const {
  std::vector<std::string> lines;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    // glog prefixes: I1214 12:00:00.000000 ... / W1214 ...
    if (line.size() > 5 && (line[0] == 'I' || line[0] == 'W') && isdigit(line[1]) && isdigit(line[2])) continue;
    lines.push_back(line);
  }
  return lines;
}

namespace {

// Runs `command` (a shell line) with stdout and stderr captured and stdin empty.
CliResult Capture(const std::string& command) {
  const std::string dir = TempDir();
  const std::string cmd = command + " > " + Quote(dir + "/out") + " 2> " + Quote(dir + "/err") + " < /dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  r.out = Slurp(dir + "/out");
  r.err = Slurp(dir + "/err");
  return r;
}

}  // namespace

CliResult RunMdvae(const std::vector<std::string>& args) {
  std::string cmd = "cd " + Quote(SourceDir()) + " && " + Quote(MDVAE_BINARY) + " ";
  for (const auto& a : args) cmd += Quote(a) + " ";
  return Capture(cmd + "--progress=false");
}

CliResult RunShell(const std::string& script) {
  return Capture("cd " + Quote(SourceDir()) + " && MDVAE=" + Quote(MDVAE_BINARY) + " bash -c " + Quote(script));
}

void ExpectOneErrorLine(const CliResult& r, const std::vector<std::string>& parts) {
  EXPECT_NE(r.exit_code, 0) << r.err;
  const auto lines = r.ErrorLines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  for (const std::string& part : parts) EXPECT_NE(lines[0].find(part), std::string::npos) << lines[0];
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

int TemporaryFilesIn(const std::string& dir) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    n += e.path().filename().string().find(".tmp.") != std::string::npos;
  }
  return n;
}

}  // namespace mdvae::testing
