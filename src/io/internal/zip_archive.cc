#include "io/internal/zip_archive.h"

#include <zlib.h>

#include <algorithm>
#include <exception>
#include <thread>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "common/error.h"

namespace mdvae {
namespace {

constexpr uint32_t kLocalSig = 0x04034b50;
constexpr uint32_t kCentralSig = 0x02014b50;
constexpr uint32_t kEndSig = 0x06054b50;
constexpr uint32_t kEnd64Sig = 0x06064b50;
constexpr uint32_t kEnd64LocatorSig = 0x07064b50;
constexpr uint16_t kZip64ExtraId = 0x0001;
constexpr uint32_t k32Max = 0xFFFFFFFFu;
constexpr uint16_t k16Max = 0xFFFF;
// Deflate cannot expand more than ~1032:1; a larger claim is a lie.
constexpr uint64_t kMaxDeflateRatio = 1032;

// Bounds-checked little-endian reads from the archive bytes.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, const std::string& where) : b_(bytes), where_(where) {}
  bool Has(uint64_t at, uint64_t n) const { return at <= b_.size() && n <= b_.size() - at; }
  uint64_t Get(uint64_t at, int n, const char* what) const {
    if (!Has(at, n)) throw MakeError(where_, "truncated zip archive (", what, " runs past the end of the file)");
    uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(b_[at + i]);
    return v;
  }
  uint64_t size() const { return b_.size(); }
  std::string_view bytes() const { return b_; }

 private:
  std::string_view b_;
  const std::string& where_;
};

struct CentralRecord {
  std::string name;
  uint16_t flags = 0, method = 0;
  uint32_t crc = 0;
  uint64_t compressed = 0, uncompressed = 0, local_offset = 0;
};

// Replaces 0xFFFFFFFF fields by the zip64 extra's 8-byte values, in the
// order the specification gives (uncompressed, compressed, offset).
void ApplyZip64Extra(const ByteReader& r, uint64_t extra, uint64_t extra_len, CentralRecord& rec,
                     const std::string& where) {
  const bool need_u = rec.uncompressed == k32Max, need_c = rec.compressed == k32Max,
             need_o = rec.local_offset == k32Max;
  if (!need_u && !need_c && !need_o) return;
  for (uint64_t p = extra; p + 4 <= extra + extra_len;) {
    const uint64_t id = r.Get(p, 2, "extra field"), len = r.Get(p + 2, 2, "extra field");
    if (id == kZip64ExtraId) {
      uint64_t q = p + 4;
      const uint64_t end = q + len;
      auto take = [&](uint64_t& field) {
        if (q + 8 > end) throw Error(where, "entry '" + rec.name + "' has a short zip64 extra field");
        field = r.Get(q, 8, "zip64 extra");
        q += 8;
      };
      if (need_u) take(rec.uncompressed);
      if (need_c) take(rec.compressed);
      if (need_o) take(rec.local_offset);
      return;
    }
    p += 4 + len;
  }
  throw Error(where, "entry '" + rec.name + "' has 32-bit sizes of 0xFFFFFFFF but no zip64 extra field");
}

// in: the entry's deflated bytes in place in the archive (a copy of an 11 MB model costs as much
// as a tenth of its inflation).
std::string Inflate(const char* in, uint64_t in_size, uint64_t size, const std::string& where,
                    const std::string& name) {
  std::string out(size, '\0');
  z_stream z{};
  if (inflateInit2(&z, -MAX_WBITS) != Z_OK) throw Error(where, "zlib inflateInit failed");
  uint64_t in_pos = 0, out_pos = 0;
  int rc = Z_OK;
  while (rc == Z_OK) {
    const uInt in_chunk = static_cast<uInt>(std::min<uint64_t>(in_size - in_pos, 1u << 30));
    const uInt out_chunk = static_cast<uInt>(std::min<uint64_t>(size - out_pos, 1u << 30));
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in + in_pos));
    z.avail_in = in_chunk;
    z.next_out = reinterpret_cast<Bytef*>(out.data() + out_pos);
    z.avail_out = out_chunk;
    rc = inflate(&z, Z_NO_FLUSH);
    in_pos += in_chunk - z.avail_in;
    out_pos += out_chunk - z.avail_out;
  }
  const std::string message = z.msg ? z.msg : "no message";
  inflateEnd(&z);
  if (rc == Z_BUF_ERROR) {  // no progress possible: output full or input used up before the end
    if (out_pos == size) {
      throw MakeError(where, "entry '", name, "' inflates to more than its declared ", size, " bytes");
    }
    throw MakeError(where, "entry '", name, "' is truncated (deflate stream ends after ", out_pos, " of ", size,
                    " bytes)");
  }
  if (rc != Z_STREAM_END) throw Error(where, "entry '" + name + "' has corrupt deflate data (zlib: " + message + ")");
  if (out_pos != size) {
    throw MakeError(where, "entry '", name, "' inflates to ", out_pos, " bytes, declared ", size);
  }
  return out;
}

uint32_t Crc32(std::string_view data) { return Crc32Extend(0, data); }

std::string Deflate(const std::string& in) {
  z_stream z{};
  if (deflateInit2(&z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
    throw Error("zip", "zlib deflateInit failed");
  }
  std::string out;
  std::string buffer(1 << 16, '\0');
  uint64_t in_pos = 0;
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    const uInt in_chunk = static_cast<uInt>(std::min<uint64_t>(in.size() - in_pos, 1u << 30));
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data() + in_pos));
    z.avail_in = in_chunk;
    const int flush = in_pos + in_chunk == in.size() ? Z_FINISH : Z_NO_FLUSH;
    do {
      z.next_out = reinterpret_cast<Bytef*>(buffer.data());
      z.avail_out = static_cast<uInt>(buffer.size());
      rc = deflate(&z, flush);
      out.append(buffer.data(), buffer.size() - z.avail_out);
    } while (z.avail_out == 0 || (flush == Z_FINISH && rc != Z_STREAM_END));
    in_pos += in_chunk - z.avail_in;
  }
  deflateEnd(&z);
  return out;
}

void Put(std::string& out, uint64_t v, int n) {
  for (int i = 0; i < n; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}

}  // namespace

uint32_t Crc32Extend(uint32_t crc, std::string_view bytes) {
  return static_cast<uint32_t>(crc32_z(crc, reinterpret_cast<const Bytef*>(bytes.data()), bytes.size()));
}

uint32_t Crc32Combine(uint32_t crc_a, uint32_t crc_b, uint64_t size_b) {
  return static_cast<uint32_t>(crc32_combine64(crc_a, crc_b, static_cast<z_off64_t>(size_b)));
}

Error CrcMismatchError(const std::string& where, const std::string& name, uint32_t recorded, uint32_t computed) {
  char msg[96];
  std::snprintf(msg, sizeof msg, " fails its CRC-32 check (recorded %08x, computed %08x)", recorded, computed);
  return Error(where, "entry '" + name + "'" + msg);
}

std::vector<ZipEntry> ReadZipArchive(std::string_view bytes, const std::string& where,
                                     const ZipReadOptions& options) {
  ByteReader r(bytes, where);
  if (bytes.compare(0, 6, "\x93NUMPY") == 0) throw Error(where, "not a zip archive (this is a .npy file)");
  // The end-of-central-directory record sits in the last 22 + 65535 bytes.
  int64_t end = -1;
  if (bytes.size() >= 22) {
    const int64_t lowest = std::max<int64_t>(0, static_cast<int64_t>(bytes.size()) - 22 - 0xFFFF);
    for (int64_t p = static_cast<int64_t>(bytes.size()) - 22; p >= lowest; --p) {
      if (r.Get(p, 4, "end record") == kEndSig) {
        end = p;
        break;
      }
    }
  }
  if (end < 0) {
    throw Error(where, bytes.compare(0, 4, "PK\x03\x04") == 0
                           ? "truncated zip archive (no end-of-central-directory record)"
                           : "not a zip archive (no end-of-central-directory record)");
  }
  uint64_t disk = r.Get(end + 4, 2, "end record"), cd_disk = r.Get(end + 6, 2, "end record");
  uint64_t count = r.Get(end + 10, 2, "end record");
  uint64_t cd_size = r.Get(end + 12, 4, "end record"), cd_offset = r.Get(end + 16, 4, "end record");
  // A zip64 locator just before the end record takes precedence (Python's
  // zipfile writes one with unsaturated 32-bit fields too).
  const bool has_locator = end >= 20 && r.Get(end - 20, 4, "zip64 locator") == kEnd64LocatorSig;
  if (!has_locator && (count == k16Max || cd_size == k32Max || cd_offset == k32Max)) {
    throw Error(where, "zip64 end-of-central-directory locator missing");
  }
  if (has_locator) {
    const uint64_t rec = r.Get(end - 20 + 8, 8, "zip64 locator");
    if (r.Get(rec, 4, "zip64 end record") != kEnd64Sig) throw Error(where, "zip64 end record missing or corrupt");
    disk = r.Get(rec + 16, 4, "zip64 end record");
    cd_disk = r.Get(rec + 20, 4, "zip64 end record");
    count = r.Get(rec + 32, 8, "zip64 end record");
    cd_size = r.Get(rec + 40, 8, "zip64 end record");
    cd_offset = r.Get(rec + 48, 8, "zip64 end record");
  }
  if (disk != 0 || cd_disk != 0) throw Error(where, "multi-volume zip archives are not supported");
  if (!r.Has(cd_offset, cd_size)) throw Error(where, "truncated zip archive (central directory past the end)");
  if (count > cd_size / 46) throw MakeError(where, "corrupt zip archive (", count, " entries cannot fit in a ",
                                            cd_size, "-byte central directory)");

  // The directory first (every record checked), then the entries' data: those `options.wanted`
  // selects, on up to options.threads threads (entries are independent).
  struct Located {
    CentralRecord rec;
    uint64_t data_at = 0;
  };
  std::vector<Located> records;
  uint64_t p = cd_offset;
  for (uint64_t i = 0; i < count; ++i) {
    if (r.Get(p, 4, "central directory") != kCentralSig) throw Error(where, "corrupt zip central directory");
    CentralRecord rec;
    rec.flags = static_cast<uint16_t>(r.Get(p + 8, 2, "central directory"));
    rec.method = static_cast<uint16_t>(r.Get(p + 10, 2, "central directory"));
    rec.crc = static_cast<uint32_t>(r.Get(p + 16, 4, "central directory"));
    rec.compressed = r.Get(p + 20, 4, "central directory");
    rec.uncompressed = r.Get(p + 24, 4, "central directory");
    const uint64_t name_len = r.Get(p + 28, 2, "central directory"), extra_len = r.Get(p + 30, 2, "central directory"),
                   comment_len = r.Get(p + 32, 2, "central directory");
    rec.local_offset = r.Get(p + 42, 4, "central directory");
    if (!r.Has(p + 46, name_len + extra_len + comment_len)) throw Error(where, "truncated zip central directory");
    rec.name = std::string(bytes.substr(p + 46, name_len));
    ApplyZip64Extra(r, p + 46 + name_len, extra_len, rec, where);
    p += 46 + name_len + extra_len + comment_len;

    const std::string entry = "entry '" + rec.name + "'";
    if (rec.flags & 1) throw Error(where, entry + " is encrypted (not supported)");
    if (rec.method != 0 && rec.method != 8) {
      throw MakeError(where, entry, " uses unsupported compression method ", rec.method,
                      " (only 0 stored and 8 deflate)");
    }
    // The data starts after the LOCAL header's own name and extra fields.
    if (r.Get(rec.local_offset, 4, "local header") != kLocalSig) {
      throw Error(where, entry + " has no local header where the central directory says");
    }
    const uint64_t data_at = rec.local_offset + 30 + r.Get(rec.local_offset + 26, 2, "local header") +
                             r.Get(rec.local_offset + 28, 2, "local header");
    if (!r.Has(data_at, rec.compressed)) {
      throw MakeError(where, entry, " is truncated (needs ", rec.compressed, " bytes at offset ", data_at,
                      ", file has ", bytes.size(), ")");
    }
    if (rec.method == 0 && rec.compressed != rec.uncompressed) {
      throw MakeError(where, entry, " is stored but declares ", rec.compressed, " compressed and ", rec.uncompressed,
                      " uncompressed bytes");
    }
    if (rec.method == 8 && rec.uncompressed > rec.compressed * kMaxDeflateRatio + 64) {
      throw MakeError(where, entry, " declares ", rec.uncompressed, " bytes, impossible from ", rec.compressed,
                      " deflated bytes");
    }
    records.push_back({std::move(rec), data_at});
  }

  std::vector<ZipEntry> entries(records.size());
  std::vector<std::exception_ptr> errors(records.size());
  const auto extract = [&](size_t k) {
    const CentralRecord& rec = records[k].rec;
    ZipEntry& out = entries[k];
    out.name = rec.name;
    out.method = static_cast<int>(rec.method);
    out.crc = rec.crc;
    out.data_offset = records[k].data_at;
    out.stored_size = rec.compressed;
    if (options.wanted && !options.wanted(rec.name)) {
      out.skipped = true;
      return;
    }
    const uint64_t data_at = records[k].data_at;
    if (rec.method == 0 && options.stored_in_place) {
      out.in_place = bytes.substr(data_at, rec.compressed);
    } else {
      out.data = rec.method == 0 ? std::string(bytes.substr(data_at, rec.compressed))
                                 : Inflate(bytes.data() + data_at, rec.compressed, rec.uncompressed, where, rec.name);
    }
    const uint32_t crc = Crc32(out.bytes());
    if (crc != rec.crc) throw CrcMismatchError(where, rec.name, rec.crc, crc);
  };
  const int threads = static_cast<int>(std::min<size_t>(std::max(1, options.threads), records.size()));
  const auto run = [&](int member) {
    // Entry k on member k % threads; errors kept by entry, so the first bad entry is the one
    // reported whatever the threads' timing.
    for (size_t k = static_cast<size_t>(member); k < records.size(); k += static_cast<size_t>(threads)) {
      try {
        extract(k);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  if (threads <= 1) {
    run(0);
  } else {
    std::vector<std::thread> team;
    for (int m = 1; m < threads; ++m) team.emplace_back(run, m);
    run(0);
    for (std::thread& t : team) t.join();
  }
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return entries;
}

ZipStreamWriter::ZipStreamWriter(std::ostream& out, const ZipWriteOptions& options) : out_(out), options_(options) {}

void ZipStreamWriter::Add(const std::string& name, const std::string& data) {
  if (finished_) throw Error("zip writer", "entry '" + name + "' added after Finish()");
  const std::string deflated = options_.compress ? Deflate(data) : std::string();
  const std::string& payload = options_.compress ? deflated : data;
  AddEntry(name, Crc32(data), data.size(), payload.size(), options_.compress ? 8 : 0,
           [&](std::ostream&) { Write(payload); });
}

void ZipStreamWriter::AddStored(const std::string& name, uint64_t size, uint32_t crc,
                                const std::function<void(std::ostream&)>& write_data) {
  if (finished_) throw Error("zip writer", "entry '" + name + "' added after Finish()");
  AddEntry(name, crc, size, size, 0, [&](std::ostream& out) {
    write_data(out);
    offset_ += size;
  });
}

void ZipStreamWriter::AddEntry(const std::string& name, uint32_t crc, uint64_t size, uint64_t payload_size,
                               uint16_t method, const std::function<void(std::ostream&)>& write_payload) {
  constexpr uint16_t kDosTime = 0, kDosDate = (0 << 9) | (1 << 5) | 1;  // 1980-01-01 00:00
  const uint64_t offset = offset_;
  const bool big_sizes = options_.force_zip64 || size >= k32Max || payload_size >= k32Max;
  const bool big_offset = options_.force_zip64 || offset >= k32Max;
  const uint16_t version = big_sizes || big_offset ? 45 : 20;
  const bool ascii = std::all_of(name.begin(), name.end(), [](char c) { return (c & 0x80) == 0; });
  const uint16_t flags = ascii ? 0 : 0x800;  // bit 11: UTF-8 name
  // The fields the local header and the central directory record share, in the same order
  // (version needed .. extra field length); sizes of 4 GiB and more go in the zip64 extra.
  const auto put_entry_fields = [&](std::string& to, size_t extra_size) {
    Put(to, version, 2);
    Put(to, flags, 2);
    Put(to, method, 2);
    Put(to, kDosTime, 2);
    Put(to, kDosDate, 2);
    Put(to, crc, 4);
    Put(to, big_sizes ? k32Max : payload_size, 4);
    Put(to, big_sizes ? k32Max : size, 4);
    Put(to, name.size(), 2);
    Put(to, extra_size, 2);
  };

  std::string local_extra;
  if (big_sizes) {
    Put(local_extra, kZip64ExtraId, 2);
    Put(local_extra, 16, 2);
    Put(local_extra, size, 8);
    Put(local_extra, payload_size, 8);
  }
  std::string header;
  Put(header, kLocalSig, 4);
  put_entry_fields(header, local_extra.size());
  header += name;
  header += local_extra;
  Write(header);
  write_payload(out_);

  std::string central_extra;
  if (big_sizes || big_offset) {
    std::string fields;
    if (big_sizes) {
      Put(fields, size, 8);
      Put(fields, payload_size, 8);
    }
    if (big_offset) Put(fields, offset, 8);
    Put(central_extra, kZip64ExtraId, 2);
    Put(central_extra, fields.size(), 2);
    central_extra += fields;
  }
  Put(central_, kCentralSig, 4);
  Put(central_, (3 << 8) | version, 2);  // made by: Unix
  put_entry_fields(central_, central_extra.size());
  Put(central_, 0, 2);  // comment
  Put(central_, 0, 2);  // disk
  Put(central_, 0, 2);  // internal attributes
  Put(central_, uint64_t{0100644} << 16, 4);  // regular file, rw-r--r--
  Put(central_, big_offset ? k32Max : offset, 4);
  central_ += name;
  central_ += central_extra;
  ++count_;
}

void ZipStreamWriter::Finish() {
  if (finished_) return;
  finished_ = true;
  const uint64_t cd_offset = offset_, cd_size = central_.size(), count = count_;
  std::string out = std::move(central_);
  const bool zip64_end = options_.force_zip64 || count >= k16Max || cd_offset >= k32Max || cd_size >= k32Max;
  if (zip64_end) {
    const uint64_t record = cd_offset + out.size();
    Put(out, kEnd64Sig, 4);
    Put(out, 44, 8);  // size of the rest of the record
    Put(out, (3 << 8) | 45, 2);
    Put(out, 45, 2);
    Put(out, 0, 4);
    Put(out, 0, 4);
    Put(out, count, 8);
    Put(out, count, 8);
    Put(out, cd_size, 8);
    Put(out, cd_offset, 8);
    Put(out, kEnd64LocatorSig, 4);
    Put(out, 0, 4);
    Put(out, record, 8);
    Put(out, 1, 4);
  }
  Put(out, kEndSig, 4);
  Put(out, 0, 2);
  Put(out, 0, 2);
  Put(out, zip64_end ? k16Max : count, 2);
  Put(out, zip64_end ? k16Max : count, 2);
  Put(out, zip64_end ? k32Max : cd_size, 4);
  Put(out, zip64_end ? k32Max : cd_offset, 4);
  Put(out, 0, 2);
  Write(out);
}

void ZipStreamWriter::Write(const std::string& bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  offset_ += bytes.size();
}

std::string BuildZipArchive(const std::vector<ZipEntry>& entries, const ZipWriteOptions& options) {
  std::ostringstream out;
  ZipStreamWriter writer(out, options);
  for (const ZipEntry& e : entries) writer.Add(e.name, e.data);
  writer.Finish();
  return out.str();
}

}  // namespace mdvae
