#include "config/dvae_config.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>

#include "common/atomic_file.h"
#include "common/error.h"
#include "config/flat_json.h"

#ifndef MDVAE_SOURCE_DIR
#define MDVAE_SOURCE_DIR "."
#endif

namespace mdvae {
namespace {

constexpr int kGroupNormGroups = 16;  // the seed's MLPs: GroupNorm with 16 groups

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string SourceDir() {
  const char* env = std::getenv("MDVAE_SOURCE_DIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(MDVAE_SOURCE_DIR);
}

}  // namespace

void DvaeConfig::Validate(const std::string& where) const {
  const std::pair<const char*, int> sizes[] = {
      {"state_dim", state_dim},     {"latent_dim", latent_dim}, {"lstm_hidden", lstm_hidden},
      {"mlp_hidden", mlp_hidden},   {"window", window},         {"batch_size", batch_size},
      {"epochs", epochs}};
  for (const auto& [key, value] : sizes) {
    if (value <= 0) throw MakeError(where, key, " must be positive, got ", value);
  }
  if (mlp_hidden % kGroupNormGroups != 0) {
    throw MakeError(where, "mlp_hidden must be divisible by ", kGroupNormGroups,
                    " (GroupNorm groups), got ", mlp_hidden);
  }
  if (!(learning_rate > 0.0) || !std::isfinite(learning_rate)) {
    throw MakeError(where, "learning_rate must be positive, got ", learning_rate);
  }
  if (decoder_output != "absolute" && decoder_output != "offset" && decoder_output != "velocity") {
    throw MakeError(where, "decoder_output must be \"absolute\", \"offset\" or \"velocity\", got \"",
                    decoder_output, "\"");
  }
  if (posterior_state != "encoder" && posterior_state != "decoder" && posterior_state != "residual") {
    throw MakeError(where, "posterior_state must be \"encoder\", \"decoder\" or \"residual\", got \"",
                    posterior_state, "\"");
  }
}

DvaeConfig DvaeConfigFromJson(const std::string& text, const std::string& where) {
  DvaeConfig c;
  std::map<std::string, std::string*> strings = {
      {"name", &c.name}, {"comment", &c.comment}, {"decoder_output", &c.decoder_output},
      {"posterior_state", &c.posterior_state}};
  std::map<std::string, int*> ints = {
      {"state_dim", &c.state_dim},   {"latent_dim", &c.latent_dim}, {"lstm_hidden", &c.lstm_hidden},
      {"mlp_hidden", &c.mlp_hidden}, {"window", &c.window},         {"batch_size", &c.batch_size},
      {"epochs", &c.epochs}};
  std::map<std::string, double*> doubles = {{"learning_rate", &c.learning_rate}};

  for (const auto& [key, value] : ParseFlatJson(text, where)) {
    if (auto s = strings.find(key); s != strings.end()) {
      if (!value.is_string) throw MakeError(where, "'", key, "' must be a string");
      *s->second = value.text;
    } else if (auto i = ints.find(key); i != ints.end()) {
      if (value.is_string || value.number != std::round(value.number) ||
          std::fabs(value.number) > 1e9) {
        throw MakeError(where, "'", key, "' must be an integer");
      }
      *i->second = static_cast<int>(value.number);
    } else if (auto d = doubles.find(key); d != doubles.end()) {
      if (value.is_string) throw MakeError(where, "'", key, "' must be a number");
      *d->second = value.number;
    } else {
      throw MakeError(where, "unknown key '", key, "'");
    }
  }
  c.Validate(where);
  return c;
}

std::string DvaeConfigToJson(const DvaeConfig& c) {
  auto str = [](const std::string& s) { FlatJsonValue v; v.is_string = true; v.text = s; return v; };
  auto num = [](double x) { FlatJsonValue v; v.number = x; return v; };
  FlatJsonObject o = {{"name", str(c.name)},
                      {"comment", str(c.comment)},
                      {"state_dim", num(c.state_dim)},
                      {"latent_dim", num(c.latent_dim)},
                      {"lstm_hidden", num(c.lstm_hidden)},
                      {"mlp_hidden", num(c.mlp_hidden)},
                      {"window", num(c.window)},
                      {"batch_size", num(c.batch_size)},
                      {"epochs", num(c.epochs)},
                      {"learning_rate", num(c.learning_rate)},
                      {"decoder_output", str(c.decoder_output)},
                      {"posterior_state", str(c.posterior_state)}};
  return WriteFlatJson(o);
}

std::string ResolveDvaeConfigPath(const std::string& name_or_path) {
  if (name_or_path.find('/') != std::string::npos || EndsWith(name_or_path, ".json")) {
    return name_or_path;
  }
  const std::filesystem::path dir = std::filesystem::path(SourceDir()) / "configs";
  const std::filesystem::path path = dir / (name_or_path + ".json");
  if (name_or_path.empty() || !std::filesystem::is_regular_file(path)) {
    std::string known;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      if (entry.path().extension() == ".json") {
        known += (known.empty() ? "" : ", ") + entry.path().stem().string();
      }
    }
    throw MakeError(name_or_path.empty() ? std::string("--config") : name_or_path,
                    "unknown config (known in ", dir.string(), ": ",
                    known.empty() ? "none" : known, "; or give a path to a .json file)");
  }
  return path.string();
}

DvaeConfig LoadDvaeConfig(const std::string& name_or_path) {
  const std::string path = ResolveDvaeConfigPath(name_or_path);
  return DvaeConfigFromJson(ReadFileToString(path), path);
}

void SaveDvaeConfig(const std::string& path, const DvaeConfig& config) {
  config.Validate(path);
  WriteFileAtomically(path, DvaeConfigToJson(config));
}

}  // namespace mdvae
