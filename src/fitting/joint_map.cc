#include "fitting/joint_map.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "common/atomic_file.h"
#include "common/error.h"
#include "fitting/body_skeleton.h"
#include "smpl/joint_names.h"

namespace mdvae {
namespace {

// The JSON subset a joint map needs: objects, strings and numbers (no JSON
// library is installed, see docs/joint_maps.md). Object keys keep file order.
struct JsonValue {
  enum Kind { kString, kNumber, kObject } kind = kString;
  std::string text;
  double number = 0.0;
  std::vector<std::pair<std::string, std::unique_ptr<JsonValue>>> members;
};

class JsonParser {
 public:
  JsonParser(const std::string& text, const std::string& where) : s_(text), where_(where) {}

  std::unique_ptr<JsonValue> ParseDocument() {
    auto v = ParseValue();
    SkipSpace();
    if (pos_ != s_.size()) Fail("unexpected text after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    int line = 1;
    for (size_t i = 0; i < pos_ && i < s_.size(); ++i) line += s_[i] == '\n';
    throw MakeError(where_, "line ", line, ": ", what);
  }
  void SkipSpace() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  char Peek() {
    SkipSpace();
    if (pos_ >= s_.size()) Fail("unexpected end of JSON");
    return s_[pos_];
  }
  void Expect(char c) {
    if (Peek() != c) Fail(std::string("expected '") + c + "'");
    ++pos_;
  }
  std::unique_ptr<JsonValue> ParseValue() {
    const char c = Peek();
    auto v = std::make_unique<JsonValue>();
    if (c == '{') {
      v->kind = JsonValue::kObject;
      ++pos_;
      if (Peek() == '}') { ++pos_; return v; }
      while (true) {
        if (Peek() != '"') Fail("expected a quoted key");
        std::string key = ParseString();
        for (const auto& m : v->members) {
          if (m.first == key) Fail("repeated key '" + key + "'");
        }
        Expect(':');
        v->members.emplace_back(key, ParseValue());
        if (Peek() == ',') { ++pos_; continue; }
        Expect('}');
        return v;
      }
    }
    if (c == '"') {
      v->kind = JsonValue::kString;
      v->text = ParseString();
      return v;
    }
    if (c == '-' || std::isdigit(static_cast<unsigned char>(c))) {
      v->kind = JsonValue::kNumber;
      const char* begin = s_.c_str() + pos_;
      char* end = nullptr;
      v->number = std::strtod(begin, &end);
      if (end == begin) Fail("bad number");
      pos_ += static_cast<size_t>(end - begin);
      return v;
    }
    Fail(std::string("unsupported JSON value starting with '") + c +
         "' (joint maps use objects, strings and numbers)");
  }
  std::string ParseString() {
    Expect('"');
    std::string out;
    while (true) {
      if (pos_ >= s_.size()) Fail("unterminated string");
      const char c = s_[pos_++];
      if (c == '"') return out;
      if (c != '\\') { out += c; continue; }
      if (pos_ >= s_.size()) Fail("unterminated string");
      const char e = s_[pos_++];
      switch (e) {
        case '"': case '\\': case '/': out += e; break;
        case 'n': out += '\n'; break;
        case 't': out += '\t'; break;
        case 'r': out += '\r'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        default: Fail(std::string("unsupported escape '\\") + e + "'");
      }
    }
  }

  const std::string& s_;
  const std::string& where_;
  size_t pos_ = 0;
};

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
  const auto doc = JsonParser(json_text, where).ParseDocument();
  if (doc->kind != JsonValue::kObject) throw Error(where, "a joint map must be a JSON object");
  JointMap map;
  const JsonValue* joints = nullptr;
  for (const auto& [key, value] : doc->members) {
    if (key == "name") {
      if (value->kind != JsonValue::kString) throw Error(where, "\"name\" must be a string");
      map.name = value->text;
    } else if (key == "joints") {
      if (value->kind != JsonValue::kObject) throw Error(where, "\"joints\" must be an object");
      joints = value.get();
    } else {
      throw MakeError(where, "unknown key '", key, "' (expected \"name\" and \"joints\")");
    }
  }
  if (joints == nullptr || joints->members.empty()) {
    throw Error(where, "missing or empty \"joints\" object");
  }
  for (const auto& [bvh, value] : joints->members) {
    JointMapEntry e;
    e.bvh_joint = bvh;
    if (value->kind == JsonValue::kString) {
      e.body_joint = value->text;
    } else if (value->kind == JsonValue::kObject) {
      bool has_body = false;
      for (const auto& [k, v] : value->members) {
        if (k == "body" && v->kind == JsonValue::kString) {
          e.body_joint = v->text;
          has_body = true;
        } else if (k == "weight" && v->kind == JsonValue::kNumber) {
          e.weight = v->number;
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
