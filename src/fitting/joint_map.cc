#include "fitting/joint_map.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "common/atomic_file.h"
#include "common/error.h"
#include "bodyfit/body_skeleton.h"
#include "kernels/joint_names.h"

namespace mdvae {
namespace {

using Json = nlohmann::ordered_json;  // keeps the file's key order

// 1-based line of byte offset `byte` in `text`.
size_t LineOf(const std::string& text, size_t byte) {
  size_t line = 1;
  for (size_t i = 0; i < byte && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

// Parses `text`; throws "<where>: line L: <problem>" for malformed JSON and
// "<where>: repeated key 'K'" (nlohmann keeps one of two equal keys silently,
// which would hide a mistyped map).
Json ParseJson(const std::string& text, const std::string& where) {
  std::vector<std::set<std::string>> open_objects;
  std::string repeated;
  const Json::parser_callback_t track_keys = [&](int, Json::parse_event_t event, Json& value) {
    if (event == Json::parse_event_t::object_start) {
      open_objects.emplace_back();
    } else if (event == Json::parse_event_t::object_end) {
      if (!open_objects.empty()) open_objects.pop_back();
    } else if (event == Json::parse_event_t::key && !open_objects.empty() &&
               !open_objects.back().insert(value.get<std::string>()).second && repeated.empty()) {
      repeated = value.get<std::string>();
    }
    return true;
  };
  Json doc;
  try {
    doc = Json::parse(text, track_keys);
  } catch (const Json::parse_error& e) {
    // e.what(): "[json.exception.parse_error.101] parse error at line 1, column 5: PROBLEM"
    std::string problem = e.what();
    const size_t colon = problem.find(": ", problem.find("column"));
    if (colon != std::string::npos) problem = problem.substr(colon + 2);
    throw MakeError(where, "line ", LineOf(text, e.byte == 0 ? 0 : e.byte - 1), ": ", problem);
  } catch (const Json::exception& e) {
    // Not a syntax error but a value the parser refuses, e.g. a number beyond double's range
    // (found by fuzz/json_fuzzer): "[json.exception.out_of_range.406] number overflow ...".
    std::string problem = e.what();
    const size_t bracket = problem.find("] ");
    if (bracket != std::string::npos) problem = problem.substr(bracket + 2);
    throw Error(where, problem);
  }
  if (!repeated.empty()) throw MakeError(where, "repeated key '", repeated, "'");
  return doc;
}

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

JointMap ParseJointMap(const std::string& json_text, const std::string& where) {
  const Json doc = ParseJson(json_text, where);
  if (!doc.is_object()) throw Error(where, "a joint map must be a JSON object");
  JointMap map;
  const Json* joints = nullptr;
  for (const auto& [key, value] : doc.items()) {
    if (key == "name") {
      if (!value.is_string()) throw Error(where, "\"name\" must be a string");
      map.name = value.get<std::string>();
    } else if (key == "joints") {
      if (!value.is_object()) throw Error(where, "\"joints\" must be an object");
      joints = &value;
    } else {
      throw MakeError(where, "unknown key '", key, "' (expected \"name\" and \"joints\")");
    }
  }
  if (joints == nullptr || joints->empty()) {
    throw Error(where, "missing or empty \"joints\" object");
  }
  for (const auto& [bvh, value] : joints->items()) {
    JointMapEntry e;
    e.bvh_joint = bvh;
    if (value.is_string()) {
      e.body_joint = value.get<std::string>();
    } else if (value.is_object()) {
      bool has_body = false;
      for (const auto& [k, v] : value.items()) {
        if (k == "body" && v.is_string()) {
          e.body_joint = v.get<std::string>();
          has_body = true;
        } else if (k == "weight" && v.is_number()) {
          e.weight = v.get<double>();
        } else {
          throw MakeError(where, "joint '", bvh, "': unexpected key '", k,
                          "' (expected \"body\": string, \"weight\": number)");
        }
      }
      if (!has_body) throw MakeError(where, "joint '", bvh, "': missing \"body\"");
    } else {
      throw MakeError(where, "joint '", bvh, "': value must be a body joint name or an object");
    }
    if (!(e.weight > 0.0) || !std::isfinite(e.weight)) {
      throw MakeError(where, "joint '", bvh, "': weight must be a positive number");
    }
    map.entries.push_back(e);
  }
  return map;
}

JointMap ReadJointMap(const std::string& path) {
  return ParseJointMap(ReadFileToString(path), path);
}

std::string JointMapToJson(const JointMap& map) {
  std::ostringstream out;
  out.precision(17);
  out << "{\n";
  if (!map.name.empty()) out << "  \"name\": " << Quote(map.name) << ",\n";
  out << "  \"joints\": {";
  for (size_t i = 0; i < map.entries.size(); ++i) {
    const auto& e = map.entries[i];
    out << (i ? ",\n    " : "\n    ") << Quote(e.bvh_joint) << ": ";
    if (e.weight == 1.0) {
      out << Quote(e.body_joint);
    } else {
      out << "{\"body\": " << Quote(e.body_joint) << ", \"weight\": " << e.weight << "}";
    }
  }
  out << "\n  }\n}\n";
  return out.str();
}

ResolvedJointMap ResolveJointMap(const JointMap& map, const std::vector<std::string>& bvh_names,
                                 const std::string& map_where, const std::string& take_where,
                                 bool skip_missing_bvh) {
  std::map<std::string, int> bvh_index;
  for (size_t i = 0; i < bvh_names.size(); ++i) bvh_index.emplace(bvh_names[i], static_cast<int>(i));
  ResolvedJointMap r;
  r.name = map.name;
  for (const auto& e : map.entries) {
    const int body = SmplJointIndex(e.body_joint);
    if (body < 0 || body >= kFitJoints) {
      throw MakeError(map_where, "unknown body joint '", e.body_joint, "' (for BVH joint '",
                      e.bvh_joint, "'); use one of the 22 SMPL body joints (pelvis .. right_wrist)");
    }
    const auto it = bvh_index.find(e.bvh_joint);
    if (it == bvh_index.end()) {
      if (skip_missing_bvh) continue;
      throw MakeError(map_where, "BVH joint '", e.bvh_joint, "' is not in ", take_where);
    }
    r.bvh_names.push_back(e.bvh_joint);
    r.bvh_joint.push_back(it->second);
    r.body_joint.push_back(body);
    r.weight.push_back(e.weight);
  }
  if (r.size() < 3) {
    throw MakeError(map_where, "only ", r.size(), " of its joints are in ", take_where,
                    " (a fit needs at least 3)");
  }
  return r;
}

}  // namespace mdvae
