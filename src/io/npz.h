// numpy .npz archives: an ordered map KEY -> NpyArray, stored as a zip of
// KEY.npy entries (np.savez stores, np.savez_compressed deflates).
// LibTorch-free (io/npy.h): Tensor and the tensor Set are templates defined through
// io_torch/npy_tensor.h.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "io/npy.h"

namespace mdvae {

class Npz;
Npz ReadNpz(const std::string& path);
void WriteNpz(const std::string& path, const Npz& npz, bool compress = true);  // atomic

class Npz {
 public:
  Npz() = default;
  explicit Npz(std::string path) : path_(std::move(path)) {}

  bool Has(const std::string& key) const;
  // Throws "<file>: missing key 'KEY'". An entry this library cannot
  // represent (e.g. dtype '<i2') is still listed by Has/Keys, is written back
  // unchanged by WriteNpz, and throws its "unsupported ..." error here.
  const NpyArray& Get(const std::string& key) const;
  // Get(key), refused with "<file>: key 'KEY' holds the string '...', not a numeric array"
  // when it holds text.
  const NpyArray& Numeric(const std::string& key) const;
  template <typename T = at::Tensor>
  T Tensor(const std::string& key) const {  // Numeric(key).ToTensor(); io_torch/npy_tensor.h
    return Numeric(key).template ToTensor<T>();
  }
  void Set(const std::string& key, NpyArray a);
  template <typename Tensor>
  void Set(const std::string& key, const Tensor& t) {  // NpyArray::FromTensor; io_torch/npy_tensor.h
    Set(key, NpyArray::FromTensor(t));
  }
  std::vector<std::string> Keys() const;  // in file / insertion order
  const std::string& path() const { return path_; }

 private:
  friend Npz ReadNpz(const std::string& path);
  friend void WriteNpz(const std::string& path, const Npz& npz, bool compress);

  struct Entry {
    NpyArray array;
    std::string raw_npy;      // the entry's bytes when it could not be parsed
    std::string unsupported;  // that error's message; empty for parsed entries
  };
  void Put(const std::string& key, Entry entry);
  std::string Where() const { return path_.empty() ? std::string("npz") : path_; }

  std::string path_;
  std::vector<std::string> keys_;
  std::map<std::string, Entry> entries_;
};

}  // namespace mdvae
