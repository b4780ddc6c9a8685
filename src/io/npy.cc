#include "io/npy.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include "common/atomic_file.h"
#include "common/error.h"
#include "io/npy_header.h"
#include "io/internal/pickled_string.h"

namespace mdvae {
namespace {

// What a descr string means to this reader.
struct DescrInfo {
  enum Kind { kNumeric, kText, kObject } kind = kNumeric;
  DType dtype = DType::kFloat64;
  size_t itemsize = 0;
  bool big_endian = false;
  // Unsigned integers without a torch twin (uint16/32/64), widened to int64
  // on load: SMPL conversions often store faces and kintree_table as uint32.
  bool widen_to_int64 = false;
  bool widen_unsigned = false;
};

DescrInfo InterpretDescr(const std::string& descr, const std::string& where) {
  const auto unsupported = [&]() -> UnsupportedNpyError {
    return UnsupportedNpyError(where, "unsupported dtype '" + descr +
                                          "' (supported: <f4 <f8 <i4 <i8 |u1 |b1, <u2 <u4 <u8 read as int64, big-endian "
                                          "numerics, <U, |S, pickled str objects)");
  };
  std::string rest = descr;
  DescrInfo info;
  if (!rest.empty() && (rest[0] == '<' || rest[0] == '>' || rest[0] == '|' || rest[0] == '=')) {
    info.big_endian = rest[0] == '>';
    rest = rest.substr(1);
  }
  if (rest.empty()) throw unsupported();
  const char kind = rest[0];
  const std::string digits = rest.substr(1);
  for (char c : digits) {
    if (c < '0' || c > '9') throw unsupported();
  }
  if (kind == 'O' && (digits.empty() || digits == "8")) {
    info.kind = DescrInfo::kObject;
    return info;
  }
  if (digits.empty() || digits.size() > 9) throw unsupported();
  const size_t n = std::stoul(digits);
  if (kind == 'U' || kind == 'S') {
    if (n == 0) throw unsupported();
    info.kind = DescrInfo::kText;
    info.dtype = kind == 'U' ? DType::kUnicode : DType::kBytes;
    info.itemsize = kind == 'U' ? 4 * n : n;
    return info;
  }
  const std::string code = std::string(1, kind) + digits;
  if (code == "f4") info.dtype = DType::kFloat32;
  else if (code == "f8") info.dtype = DType::kFloat64;
  else if (code == "i4") info.dtype = DType::kInt32;
  else if (code == "i8") info.dtype = DType::kInt64;
  else if (code == "u1") info.dtype = DType::kUInt8;
  else if (code == "b1") info.dtype = DType::kBool;
  else if (code == "u2" || code == "u4" || code == "u8") {
    info.dtype = DType::kInt64;
    info.widen_to_int64 = true;
    info.widen_unsigned = kind == 'u';
  } else throw unsupported();
  info.itemsize = n;
  return info;
}

void AppendUtf8(uint32_t cp, std::string& out) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

std::vector<uint32_t> DecodeUtf8(const std::string& s, const std::string& where) {
  std::vector<uint32_t> cps;
  for (size_t i = 0; i < s.size();) {
    const uint8_t c = static_cast<uint8_t>(s[i]);
    const int extra = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : -1;
    if (extra < 0 || (extra > 0 && i + extra >= s.size())) throw Error(where, "string is not valid UTF-8");
    uint32_t cp = extra == 0 ? c : c & (0x3F >> extra);
    for (int k = 1; k <= extra; ++k) {
      const uint8_t cc = static_cast<uint8_t>(s[i + k]);
      if ((cc >> 6) != 2) throw Error(where, "string is not valid UTF-8");
      cp = (cp << 6) | (cc & 0x3F);
    }
    cps.push_back(cp);
    i += extra + 1;
  }
  return cps;
}

// numpy stores U/S strings NUL-padded to the itemsize.
std::string DecodeText(const DescrInfo& info, const uint8_t* p, const std::string& where) {
  std::string out;
  if (info.dtype == DType::kBytes) {
    out.assign(reinterpret_cast<const char*>(p), info.itemsize);
    out.erase(out.find_last_not_of('\0') + 1);
    return out;
  }
  std::vector<uint32_t> cps(info.itemsize / 4);
  for (size_t i = 0; i < cps.size(); ++i) {
    const uint8_t* q = p + 4 * i;
    cps[i] = info.big_endian ? (uint32_t{q[0]} << 24 | uint32_t{q[1]} << 16 | uint32_t{q[2]} << 8 | q[3])
                             : (uint32_t{q[3]} << 24 | uint32_t{q[2]} << 16 | uint32_t{q[1]} << 8 | q[0]);
  }
  while (!cps.empty() && cps.back() == 0) cps.pop_back();
  for (uint32_t cp : cps) {
    if (cp > 0x10FFFF || (cp >= 0xD800 && cp < 0xE000)) throw Error(where, "string holds an invalid code point");
    AppendUtf8(cp, out);
  }
  return out;
}

// Little-endian u2/u4/u8 elements -> int64 (values above INT64_MAX refused).
std::vector<uint8_t> WidenToInt64(const std::vector<uint8_t>& in, const DescrInfo& info, const std::string& where) {
  const size_t n = in.size() / info.itemsize;
  std::vector<uint8_t> out(n * 8);
  for (size_t i = 0; i < n; ++i) {
    uint64_t u = 0;
    for (size_t k = 0; k < info.itemsize; ++k) u |= uint64_t{in[i * info.itemsize + k]} << (8 * k);
    int64_t v;
    if (info.widen_unsigned) {
      if (u > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
        throw Error(where, "uint64 value " + std::to_string(u) + " does not fit int64");
      }
      v = static_cast<int64_t>(u);
    } else {
      v = static_cast<int64_t>(u);
    }
    std::memcpy(out.data() + 8 * i, &v, 8);
  }
  return out;
}

// Fortran (column-major) element order -> C (row-major), any rank.
std::vector<uint8_t> FortranToC(const uint8_t* src, const std::vector<int64_t>& shape, size_t itemsize,
                                int64_t numel) {
  std::vector<uint8_t> out(static_cast<size_t>(numel) * itemsize);
  const size_t rank = shape.size();
  std::vector<int64_t> fstride(rank, 1), index(rank, 0);
  for (size_t k = 1; k < rank; ++k) fstride[k] = fstride[k - 1] * shape[k - 1];
  int64_t offset = 0;
  for (int64_t i = 0; i < numel; ++i) {
    std::memcpy(out.data() + i * itemsize, src + offset * itemsize, itemsize);
    for (size_t k = rank; k-- > 0;) {
      offset += fstride[k];
      if (++index[k] < shape[k]) break;
      offset -= shape[k] * fstride[k];
      index[k] = 0;
    }
  }
  return out;
}

}  // namespace

size_t DTypeItemSize(DType dtype) {
  switch (dtype) {
    case DType::kFloat32: case DType::kInt32: return 4;
    case DType::kFloat64: case DType::kInt64: return 8;
    case DType::kUInt8: case DType::kBool: return 1;
    default: return 0;
  }
}

std::string DTypeName(DType dtype) {
  switch (dtype) {
    case DType::kFloat32: return "<f4";
    case DType::kFloat64: return "<f8";
    case DType::kInt32: return "<i4";
    case DType::kInt64: return "<i8";
    case DType::kUInt8: return "|u1";
    case DType::kBool: return "|b1";
    case DType::kUnicode: return "<U";
    case DType::kBytes: return "|S";
  }
  return "?";
}

int64_t NpyArray::numel() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

NpyArray ParseNpy(std::string_view bytes, const std::string& where) {
  const NpyHeader header = ParseNpyHeader(bytes, where);
  const DescrInfo info = InterpretDescr(header.descr, where);
  const std::string shape_text = ShapeRepr(header.shape);

  // numel * itemsize with overflow checks, before anything is allocated.
  int64_t numel = 1;
  for (int64_t d : header.shape) {
    if (d != 0 && numel > std::numeric_limits<int64_t>::max() / d) {
      throw Error(where, "declared shape " + shape_text + " is impossibly large");
    }
    numel *= d;
  }
  const uint64_t available = bytes.size() - header.data_offset;
  const uint8_t* data = reinterpret_cast<const uint8_t*>(bytes.data()) + header.data_offset;

  NpyArray a;
  a.shape = header.shape;
  if (info.kind == DescrInfo::kObject) {
    if (numel != 1) {
      throw UnsupportedNpyError(where, "unsupported object array of shape " + shape_text +
                                           " (only one pickled str is supported)");
    }
    a.dtype = DType::kUnicode;
    a.text = ExtractPickledString(std::string(bytes.substr(header.data_offset)), where);
    // Trailing NULs dropped, as numpy's fixed-width str arrays drop them: the '<U' array this
    // text is written back as cannot hold them, and a text is the same however it was stored.
    a.text.erase(a.text.find_last_not_of('\0') + 1);
    return a;
  }
  if (static_cast<uint64_t>(numel) > std::numeric_limits<uint64_t>::max() / (info.itemsize + 1)) {
    throw Error(where, "declared shape " + shape_text + " is impossibly large");
  }
  const uint64_t need = static_cast<uint64_t>(numel) * info.itemsize;
  if (need != available) {
    throw MakeError(where, need > available ? "truncated data" : "data longer than the header says",
                    " (shape ", shape_text, " of '", header.descr, "' needs ", need, " bytes, have ",
                    available, ")");
  }
  a.dtype = info.dtype;
  if (info.kind == DescrInfo::kText) {
    if (numel != 1) {
      throw UnsupportedNpyError(where, "unsupported string array of shape " + shape_text +
                                           " (only 0-d or 1-element strings are supported)");
    }
    a.text = DecodeText(info, data, where);
    return a;
  }
  if (header.fortran_order && header.shape.size() > 1) {
    a.data = FortranToC(data, header.shape, info.itemsize, numel);
  } else {
    a.data.assign(data, data + need);
  }
  if (info.big_endian && info.itemsize > 1) {
    for (size_t i = 0; i < a.data.size(); i += info.itemsize) {
      std::reverse(a.data.begin() + i, a.data.begin() + i + info.itemsize);
    }
  }
  if (a.dtype == DType::kBool) {
    for (uint8_t& b : a.data) b = b != 0;  // torch bools must be exactly 0 or 1
  }
  if (info.widen_to_int64) a.data = WidenToInt64(a.data, info, where);
  return a;
}

std::string SerializeNpy(const NpyArray& a) {
  const char* where = "SerializeNpy";
  if (a.dtype == DType::kUnicode || a.dtype == DType::kBytes) {
    if (a.numel() != 1) throw MakeError(where, "a string array must have one element, shape is ", ShapeRepr(a.shape));
    std::string payload;
    std::string descr;
    if (a.dtype == DType::kUnicode) {
      std::vector<uint32_t> cps = DecodeUtf8(a.text, where);
      if (cps.empty()) cps.push_back(0);  // numpy: np.array('') is '<U1'
      descr = "<U" + std::to_string(cps.size());
      for (uint32_t cp : cps) {
        for (int k = 0; k < 4; ++k) payload += static_cast<char>((cp >> (8 * k)) & 0xFF);
      }
    } else {
      payload = a.text.empty() ? std::string(1, '\0') : a.text;
      descr = "|S" + std::to_string(payload.size());
    }
    return FormatNpyHeader(descr, false, a.shape) + payload;
  }
  const uint64_t need = static_cast<uint64_t>(a.numel()) * DTypeItemSize(a.dtype);
  if (a.data.size() != need) {
    throw MakeError(where, "array data has ", a.data.size(), " bytes but shape ", ShapeRepr(a.shape), " of '",
                    DTypeName(a.dtype), "' needs ", need);
  }
  std::string out = FormatNpyHeader(DTypeName(a.dtype), false, a.shape);
  out.append(reinterpret_cast<const char*>(a.data.data()), a.data.size());
  return out;
}

NpyArray ReadNpy(const std::string& path) { return ParseNpy(ReadFileToString(path), path); }

void WriteNpy(const std::string& path, const NpyArray& a) { WriteFileAtomically(path, SerializeNpy(a)); }

namespace {

template <typename T>
std::vector<T> NumbersOf(const NpyArray& a, const std::string& where) {
  if (a.dtype == DType::kUnicode || a.dtype == DType::kBytes) {
    throw Error(where, "expected a number, found the string '" + a.text + "'");
  }
  const int64_t n = a.numel();
  if (a.data.size() != static_cast<size_t>(n) * DTypeItemSize(a.dtype)) {
    throw MakeError(where, "array data has ", a.data.size(), " bytes, shape ", ShapeRepr(a.shape), " needs ",
                    n * static_cast<int64_t>(DTypeItemSize(a.dtype)));
  }
  std::vector<T> out(static_cast<size_t>(n));
  const uint8_t* p = a.data.data();
  const auto copy = [&](auto sample) {
    using S = decltype(sample);
    for (int64_t i = 0; i < n; ++i) {
      S v;
      std::memcpy(&v, p + i * sizeof(S), sizeof(S));
      out[i] = static_cast<T>(v);
    }
  };
  switch (a.dtype) {
    case DType::kFloat32: copy(float{}); break;
    case DType::kFloat64: copy(double{}); break;
    case DType::kInt32: copy(int32_t{}); break;
    case DType::kInt64: copy(int64_t{}); break;
    case DType::kUInt8: case DType::kBool: copy(uint8_t{}); break;
    default: break;
  }
  return out;
}

}  // namespace

std::vector<double> NpyArray::ToDoubles(const std::string& where) const { return NumbersOf<double>(*this, where); }
std::vector<float> NpyArray::ToFloats(const std::string& where) const { return NumbersOf<float>(*this, where); }

NpyArray NpyArray::FromBytes(DType dtype, std::vector<int64_t> shape, const void* data) {
  NpyArray a;
  a.dtype = dtype;
  a.shape = std::move(shape);
  a.data.resize(static_cast<size_t>(a.numel()) * DTypeItemSize(dtype));
  if (!a.data.empty()) std::memcpy(a.data.data(), data, a.data.size());
  return a;
}

NpyArray NpyArray::FromDoubles(std::vector<int64_t> shape, const std::vector<double>& values) {
  NpyArray a = FromBytes(DType::kFloat64, std::move(shape), values.data());
  if (static_cast<size_t>(a.numel()) != values.size()) throw Error("NpyArray::FromDoubles", "shape and values differ");
  return a;
}

NpyArray NpyArray::FromFloats(std::vector<int64_t> shape, const std::vector<float>& values) {
  NpyArray a = FromBytes(DType::kFloat32, std::move(shape), values.data());
  if (static_cast<size_t>(a.numel()) != values.size()) throw Error("NpyArray::FromFloats", "shape and values differ");
  return a;
}

NpyArray NpyArray::FromString(const std::string& s) {
  NpyArray a;
  a.dtype = DType::kUnicode;
  a.text = s;
  return a;
}

double NpyArray::ScalarAsDouble(const std::string& where) const {
  if (dtype == DType::kUnicode || dtype == DType::kBytes) {
    throw Error(where, "expected a number, found the string '" + text + "'");
  }
  if (numel() != 1) throw Error(where, "expected a scalar, found an array of shape " + ShapeRepr(shape));
  if (data.size() != DTypeItemSize(dtype)) throw Error(where, "scalar has the wrong data size");
  const uint8_t* p = data.data();
  switch (dtype) {
    case DType::kFloat32: { float v; std::memcpy(&v, p, 4); return v; }
    case DType::kFloat64: { double v; std::memcpy(&v, p, 8); return v; }
    case DType::kInt32: { int32_t v; std::memcpy(&v, p, 4); return v; }
    case DType::kInt64: { int64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
    case DType::kUInt8: case DType::kBool: return p[0];
    default: break;
  }
  throw Error(where, "expected a number");
}

}  // namespace mdvae
