#include "bvh/bvh_reader.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "common/error.h"

namespace mdvae {
namespace {

inline bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

// Whitespace-separated tokens over one buffer, counting lines for messages.
class Tokenizer {
 public:
  Tokenizer(const char* begin, const char* end) : p_(begin), end_(end) {
    if (end_ - p_ >= 3 && std::memcmp(p_, "\xEF\xBB\xBF", 3) == 0) p_ += 3;  // UTF-8 BOM
  }

  void SkipSpace() {
    while (p_ < end_ && IsSpace(*p_)) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
  }
  // The next token, or "" at the end of the buffer.
  std::string_view Next() {
    SkipSpace();
    const char* start = p_;
    while (p_ < end_ && !IsSpace(*p_)) ++p_;
    return std::string_view(start, static_cast<size_t>(p_ - start));
  }
  // The rest of the current line, trimmed (joint names may contain spaces).
  std::string_view RestOfLine() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t')) ++p_;
    const char* start = p_;
    while (p_ < end_ && *p_ != '\n' && *p_ != '\r') ++p_;
    const char* stop = p_;
    while (stop > start && IsSpace(stop[-1])) --stop;
    return std::string_view(start, static_cast<size_t>(stop - start));
  }
  int line() const { return line_; }
  const char* pos() const { return p_; }
  const char* end() const { return end_; }
  void set_pos(const char* p) { p_ = p; }

 private:
  const char* p_;
  const char* end_;
  int line_ = 1;
};

// Parses a whole token as a double; false if it is not exactly a number.
inline bool ParseDouble(std::string_view tok, double* value) {
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (b < e && *b == '+') ++b;
  if (b == e) return false;
  const auto r = std::from_chars(b, e, *value);
  return r.ec == std::errc() && r.ptr == e;
}

class Parser {
 public:
  Parser(const std::string& text, const std::string& where)
      : tok_(text.data(), text.data() + text.size()), where_(where) {}

  BvhClip Parse() {
    const std::string_view first = tok_.Next();
    if (first.empty()) Fail("empty file (no HIERARCHY)");
    if (first != "HIERARCHY") {
      Fail("no HIERARCHY: the file starts with '" + Shorten(first) + "'");
    }
    bool have_root = false;
    while (true) {
      const std::string_view t = tok_.Next();
      if (t == "ROOT") {
        if (have_root) {
          Fail("several ROOT joints ('" + std::string(tok_.RestOfLine()) +
               "' after '" + clip_.joints[0].name +
               "'); only one skeleton per file is supported");
        }
        have_root = true;
        ParseJointTree();
      } else if (t == "MOTION") {
        break;
      } else if (t.empty()) {
        Fail("truncated: no MOTION section");
      } else {
        Fail("expected ROOT or MOTION, got '" + Shorten(t) + "'");
      }
    }
    if (!have_root) Fail("no ROOT joint in HIERARCHY");
    ParseMotion();
    return std::move(clip_);
  }

 private:
  [[noreturn]] void Fail(const std::string& problem) const {
    throw Error(where_, "line " + std::to_string(tok_.line()) + ": " + problem);
  }
  static std::string Shorten(std::string_view t) {
    return t.size() > 40 ? std::string(t.substr(0, 40)) + "..." : std::string(t);
  }

  double NextNumber(const char* what) {
    const std::string_view t = tok_.Next();
    if (t.empty()) Fail(std::string("truncated: expected ") + what);
    double v = 0.0;
    if (!ParseDouble(t, &v)) Fail(std::string("expected ") + what + ", got '" + Shorten(t) + "'");
    if (!std::isfinite(v)) Fail(std::string(what) + " is not finite ('" + Shorten(t) + "')");
    return v;
  }

  // Adds a joint below `parent` and reads its opening brace.
  void OpenJoint(int parent, bool end_site, std::string name) {
    if (name.empty()) Fail("joint without a name");
    if (!name.empty() && name.back() == '{') {  // "JOINT Hips {" on one line
      name.pop_back();
      while (!name.empty() && IsSpace(name.back())) name.pop_back();
      tok_.set_pos(tok_.pos() - 1);  // let the brace be read as a token below
      while (*tok_.pos() != '{') tok_.set_pos(tok_.pos() - 1);
    }
    if (end_site) {
      // End Sites are unnamed in files; "<parent>_End" unless that is taken.
      std::string base = name;
      for (int k = 2; names_.count(name); ++k) name = base + std::to_string(k);
    } else if (names_.count(name)) {
      Fail("duplicate joint name '" + name + "'");
    }
    names_.insert(name);
    BvhJoint j;
    j.name = std::move(name);
    j.parent = parent;
    j.end_site = end_site;
    clip_.joints.push_back(std::move(j));
    has_offset_.push_back(false);
    const std::string_view brace = tok_.Next();
    if (brace != "{") {
      if (brace.empty()) Fail("truncated: expected '{' after joint '" + clip_.joints.back().name + "'");
      Fail("expected '{' after joint '" + clip_.joints.back().name + "', got '" + Shorten(brace) +
           "'");
    }
  }

  // Reads ROOT's subtree (ROOT already consumed) with an explicit stack, so a
  // deep hierarchy cannot overflow the call stack.
  void ParseJointTree() {
    std::vector<int> open;
    OpenJoint(-1, false, std::string(tok_.RestOfLine()));
    open.push_back(0);
    while (!open.empty()) {
      const int j = open.back();
      const std::string_view t = tok_.Next();
      BvhJoint& joint = clip_.joints[j];
      if (t.empty()) {
        Fail("truncated: end of file inside joint '" + joint.name + "' (missing '}')");
      } else if (t == "OFFSET") {
        for (int k = 0; k < 3; ++k) clip_.joints[j].offset[k] = NextNumber("an OFFSET value");
        has_offset_[j] = true;
      } else if (t == "CHANNELS") {
        if (joint.end_site) Fail("End Site of '" + joint.name + "' cannot have CHANNELS");
        const std::string_view count_tok = tok_.Next();
        int count = -1;
        const auto r = std::from_chars(count_tok.data(), count_tok.data() + count_tok.size(), count);
        if (r.ec != std::errc() || r.ptr != count_tok.data() + count_tok.size() || count < 0 ||
            count > 6) {
          Fail("bad CHANNELS count '" + Shorten(count_tok) + "' for joint '" + joint.name + "'");
        }
        clip_.joints[j].channels.clear();
        for (int k = 0; k < count; ++k) {
          const std::string_view name = tok_.Next();
          BvhChannel c;
          if (name.empty()) Fail("truncated: CHANNELS of joint '" + joint.name + "'");
          if (!ParseBvhChannelName(std::string(name), &c)) {
            Fail("unknown channel '" + Shorten(name) + "' for joint '" + joint.name + "'");
          }
          clip_.joints[j].channels.push_back(c);
        }
      } else if (t == "JOINT") {
        if (joint.end_site) Fail("End Site of '" + joint.name + "' cannot have children");
        OpenJoint(j, false, std::string(tok_.RestOfLine()));
        open.push_back(clip_.num_joints() - 1);
      } else if (t == "End") {
        if (joint.end_site) Fail("End Site of '" + joint.name + "' cannot have children");
        const std::string_view site = tok_.Next();
        if (site != "Site") Fail("expected 'End Site', got 'End " + Shorten(site) + "'");
        OpenJoint(j, true, joint.name + "_End");
        open.push_back(clip_.num_joints() - 1);
      } else if (t == "}") {
        if (!has_offset_[j]) Fail("joint '" + joint.name + "' has no OFFSET");
        open.pop_back();
      } else {
        Fail("unexpected '" + Shorten(t) + "' in joint '" + joint.name + "'");
      }
    }
  }

  // "Frames:" N  "Frame Time:" T  then N x C numbers.
  void ParseMotion() {
    std::string_view t = tok_.Next();
    if (t.empty()) Fail("truncated: no 'Frames:' after MOTION");
    if (t.substr(0, 7) != "Frames:") Fail("expected 'Frames:' after MOTION, got '" + Shorten(t) + "'");
    std::string_view count_tok = t.substr(7);
    if (count_tok.empty()) count_tok = tok_.Next();
    long long frames = -1;
    const auto r = std::from_chars(count_tok.data(), count_tok.data() + count_tok.size(), frames);
    if (r.ec != std::errc() || r.ptr != count_tok.data() + count_tok.size() || frames < 0) {
      Fail("bad frame count 'Frames: " + Shorten(count_tok) + "'");
    }
    if (frames == 0) Fail("has 0 frames");
    if (frames > (1LL << 40)) Fail("implausible frame count 'Frames: " + Shorten(count_tok) + "'");

    t = tok_.Next();
    if (t != "Frame") Fail("expected 'Frame Time:', got '" + Shorten(t) + "'");
    t = tok_.Next();
    if (t.substr(0, 5) != "Time:") Fail("expected 'Frame Time:', got 'Frame " + Shorten(t) + "'");
    std::string_view time_tok = t.substr(5);
    if (time_tok.empty()) time_tok = tok_.Next();
    double frame_time = 0.0;
    if (!ParseDouble(time_tok, &frame_time)) Fail("bad 'Frame Time: " + Shorten(time_tok) + "'");
    if (!std::isfinite(frame_time) || frame_time <= 0.0) {
      Fail("Frame Time must be a positive, finite number of seconds, got '" + Shorten(time_tok) +
           "' (a frame rate of 0 or infinity)");
    }
    clip_.frame_time = frame_time;
    ReadFrameValues(frames);
  }

  void ReadFrameValues(long long frames) {
    const long long channels = clip_.num_channels();
    const long long expected = frames * channels;
    // Each number needs at least 2 bytes (digit + separator): a count beyond
    // that is a lie, and must not make us allocate for it.
    const long long room = (tok_.end() - tok_.pos()) / 2 + 1;
    const bool store = channels > 0 && expected <= room;
    if (store) clip_.frames.resize(frames, channels);
    double* data = store ? clip_.frames.data() : nullptr;
    long long count = 0, f = 0, c = 0;
    int extra_line = 0;
    while (true) {
      tok_.SkipSpace();
      const char* b = tok_.pos();
      const char* e = tok_.end();
      if (b == e) break;
      if (*b == '+') ++b;
      double v = 0.0;
      const auto res = std::from_chars(b, e, v);
      if (res.ec != std::errc() || (res.ptr < e && !IsSpace(*res.ptr))) {
        // Re-read the whole token for the message.
        const std::string_view bad = tok_.Next();
        Fail("'" + Shorten(bad) + "' is not a number (frame " + std::to_string(f) + ", channel '" +
             clip_.ChannelLabel(static_cast<int>(c)) + "')");
      }
      tok_.set_pos(res.ptr);
      if (count < expected) {
        if (!std::isfinite(v)) {
          Fail(std::string(std::isnan(v) ? "NaN" : "inf") + " in frame " + std::to_string(f) +
               ", channel '" + clip_.ChannelLabel(static_cast<int>(c)) + "'");
        }
        if (store) data[f + frames * c] = v;  // column-major
        if (++c == channels) {
          c = 0;
          ++f;
        }
      } else if (count == expected) {
        extra_line = tok_.line();
      }
      ++count;
    }
    if (count < expected) {
      throw MakeError(where_, "truncated or 'Frames:' lies: Frames: ", frames, " x ", channels,
                      " channels needs ", expected, " numbers, found ", count, " (", count / std::max(1LL, channels),
                      " whole frames)");
    }
    if (count > expected) {
      throw MakeError(where_, "line ", extra_line, ": 'Frames:' lies: Frames: ", frames, " x ",
                      channels, " channels needs ", expected, " numbers, found ", count);
    }
    if (!store) clip_.frames.resize(frames, channels);  // channels == 0
  }

  Tokenizer tok_;
  const std::string& where_;
  BvhClip clip_;
  std::vector<bool> has_offset_;
  std::unordered_set<std::string> names_;
};

// Whole-file read without stream copies (the corpus is ~200 MB of text).
std::string ReadWholeFile(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw Error(path, "cannot open for reading (missing or unreadable)");
  std::string bytes;
  char buffer[1 << 16];
  if (std::fseek(f, 0, SEEK_END) == 0) {
    const long size = std::ftell(f);
    if (size > 0) bytes.reserve(static_cast<size_t>(size));
    std::fseek(f, 0, SEEK_SET);
  }
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), f)) > 0) bytes.append(buffer, n);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw Error(path, "read error");
  return bytes;
}

}  // namespace

BvhClip ParseBvh(const std::string& text, const std::string& where) {
  return Parser(text, where).Parse();
}

BvhClip ReadBvh(const std::string& path) { return ParseBvh(ReadWholeFile(path), path); }

}  // namespace mdvae
