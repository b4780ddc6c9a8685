#include "common/mapped_file.h"

#include "common/atomic_file.h"

#if defined(__unix__)
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#endif

namespace mdvae {

MappedFile::MappedFile(const std::string& path, bool populate) {
#if defined(__unix__)
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
      int flags = MAP_PRIVATE;
#ifdef MAP_POPULATE
      if (populate) flags |= MAP_POPULATE;
#endif
      void* p = ::mmap(nullptr, static_cast<size_t>(st.st_size), PROT_READ, flags, fd, 0);
      if (p != MAP_FAILED) {
        map_ = p;
        size_ = static_cast<size_t>(st.st_size);
        view_ = std::string_view(static_cast<const char*>(p), size_);
      }
    }
    ::close(fd);
    if (map_ != nullptr) return;
  }
#endif
  owned_ = ReadFileToString(path);  // throws the open error for a missing file
  view_ = owned_;
}

MappedFile::~MappedFile() {
#if defined(__unix__)
  if (map_ != nullptr) ::munmap(map_, size_);
#endif
}

}  // namespace mdvae
