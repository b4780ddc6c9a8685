// Input lists of commands that take "IN.npz... -o OUT": files, or folders of .npz files.
#pragma once

#include <string>
#include <vector>

namespace mdvae::app {

struct NpzInputs {
  std::vector<std::string> files;  // folders expanded (sorted by name), files as given
  bool to_folder = false;          // a folder or several files: OUT is a folder
  // OUT itself, or OUT/<input file name> when writing to a folder; refuses to name an input.
  std::string OutputFor(const std::string& input, const std::string& out) const;
  // The --bvh file of `input`: `bvh` itself, or bvh/<input's name>.bvh when writing to a folder;
  // refuses to name an input.
  std::string BvhOutputFor(const std::string& input, const std::string& bvh) const;
};

// Makes the output folder `dir` (and its parents) and removes the temporaries a killed earlier
// run left in it ("<name>.tmp.<pid>" of a process that no longer runs; RemoveStaleTemporaries),
// saying so in one line on stderr. Why: a SIGKILLed denoise leaves its half-written file's
// temporary, and the next run into the same folder is where a user would find it.
void CreateOutputFolder(const std::string& dir);

// Throws "<arg>: no such file" / "<dir>: folder holds no .npz file" / "<command>: no input file given".
NpzInputs CollectNpzInputs(const std::vector<std::string>& args, const std::string& command);

}  // namespace mdvae::app
