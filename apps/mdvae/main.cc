// mdvae: one program, many sub-commands (see `mdvae help`).
#include <c10/util/Exception.h>
#include <gflags/gflags.h>
#include <glog/logging.h>
#include <torch/torch.h>

#include <iostream>

#include "command.h"
#include "common/blas_threads.h"
#include "common/error.h"
#include "common/heap_pages.h"
#include "common_flags.h"

namespace mdvae::app {

std::map<std::string, Command>& CommandRegistry() {
  static std::map<std::string, Command> registry;
  return registry;
}

CommandRegistrar::CommandRegistrar(const std::string& name, const std::string& usage,
                                   const std::string& summary, CommandFn fn) {
  CommandRegistry()[name] = Command{name, usage, summary, std::move(fn)};
}

namespace {

void PrintHelp() {
  std::cout << "mdvae: Motion-DVAE motion prior, denoising and fitting\n\n"
            << "usage: mdvae COMMAND [ARGS] [--flags]\n\ncommands:\n";
  for (const auto& [name, cmd] : CommandRegistry()) {
    std::cout << "  " << name;
    for (size_t i = name.size(); i < 16; ++i) std::cout << ' ';
    std::cout << cmd.summary << "\n";
  }
  std::cout << "\n`mdvae help COMMAND` shows its usage; `mdvae COMMAND --helpfull` every flag.\n";
}

int Help(const std::vector<std::string>& args) {
  if (args.empty()) {
    PrintHelp();
    return 0;
  }
  const auto it = CommandRegistry().find(args[0]);
  if (it == CommandRegistry().end()) throw Error("mdvae help", "unknown command '" + args[0] + "'");
  std::cout << "usage: mdvae " << it->first << " " << it->second.usage << "\n  "
            << it->second.summary << "\n";
  return 0;
}

CommandRegistrar help_registrar("help", "[COMMAND]", "List the commands, or show one's usage", &Help);

}  // namespace
}  // namespace mdvae::app

int main(int argc, char** argv) {
  using mdvae::app::CommandRegistry;
  // A command touches tens to hundreds of megabytes of fresh memory (LibTorch's tensors, a
  // model's weights): on 2 MB pages that is far fewer page faults (docs/denoising.md "Runtime").
  mdvae::PrepareHeapForLargeReads(size_t{192} << 20);
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = 0;
  if (argc < 2) {
    std::cerr << "mdvae: missing command; `mdvae help` lists them\n";
    return 2;
  }
  const std::string name = argv[1];
  const auto it = CommandRegistry().find(name);
  if (it == CommandRegistry().end()) {
    std::cerr << "mdvae: unknown command '" << name << "'; `mdvae help` lists them\n";
    return 2;
  }
  // Parse the flags that follow the command; positional arguments remain.
  std::string program = std::string(argv[0]) + " " + name;
  std::vector<char*> rest{program.data()};
  for (int i = 2; i < argc; ++i) rest.push_back(argv[i]);
  int rest_argc = static_cast<int>(rest.size());
  char** rest_argv = rest.data();
  gflags::SetUsageMessage("mdvae " + name + " " + it->second.usage);
  gflags::ParseCommandLineFlags(&rest_argc, &rest_argv, /*remove_flags=*/true);
  google::InitGoogleLogging(argv[0]);
  if (FLAGS_threads > 0) {
    torch::set_num_threads(FLAGS_threads);
    mdvae::SetBlasThreads(FLAGS_threads);  // else OpenBLAS keeps one thread per core
  }
  std::vector<std::string> args(rest_argv + 1, rest_argv + rest_argc);
  try {
    return it->second.run(args);
  } catch (const mdvae::Error& e) {
    std::cerr << "mdvae " << name << ": " << e.what() << "\n";
  } catch (const c10::Error& e) {
    std::cerr << "mdvae " << name << ": " << e.what_without_backtrace() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "mdvae " << name << ": " << e.what() << "\n";
  }
  return 1;
}
