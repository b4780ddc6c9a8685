// Sub-command registry of the `mdvae` program. Each command lives in its own
// apps/mdvae/<name>_command.cc and registers itself with MDVAE_COMMAND:
//
//   MDVAE_COMMAND(make_body, "make-body", "[-o DIR]",
//                 "Write the open SMPL-format stand-in body") {
//     ... use FLAGS_...; args holds the positional arguments ...
//     return 0;
//   }
//
// Throw mdvae::Error for bad input: main() prints its one line and exits 1.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace mdvae::app {

using CommandFn = std::function<int(const std::vector<std::string>& args)>;

struct Command {
  std::string name;
  std::string usage;    // arguments after the name, e.g. "TAKE.bvh -o OUT.npz"
  std::string summary;  // one line for `mdvae help`
  CommandFn run;
};

std::map<std::string, Command>& CommandRegistry();

struct CommandRegistrar {
  CommandRegistrar(const std::string& name, const std::string& usage,
                   const std::string& summary, CommandFn fn);
};

}  // namespace mdvae::app

#define MDVAE_COMMAND(ident, name, usage, summary)                                   \
  static int MdvaeCommand_##ident(const std::vector<std::string>& args);             \
  static ::mdvae::app::CommandRegistrar mdvae_registrar_##ident(name, usage, summary, \
                                                                &MdvaeCommand_##ident); \
  static int MdvaeCommand_##ident([[maybe_unused]] const std::vector<std::string>& args)
