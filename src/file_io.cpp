#include "file_io.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

// Compiled here with this build's flags (libxxhash-dev ships the whole implementation in the header).
#define XXH_INLINE_ALL
#include <xxhash.h>

namespace ew {

namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// The file opened for reading and its size, or -1 with `error` set. Anything but a regular file
// is refused: a directory, and a FIFO, whose open would wait for a writer without O_NONBLOCK (a
// DDS, glTF buffer or mesh named so hung the loaders); on a regular file the flag changes nothing.
int openRegular(const std::filesystem::path& path, size_t& size, std::string& error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    error = path.string() + ": " + std::strerror(errno);
    return -1;
  }
  struct stat st {};
  if (fstat(fd, &st) != 0) {
    error = path.string() + ": " + std::strerror(errno);
  } else if (S_ISDIR(st.st_mode)) {
    error = path.string() + ": is a directory, not a file";
  } else if (!S_ISREG(st.st_mode)) {
    error = path.string() + ": not a regular file";
  } else {
    size = static_cast<size_t>(st.st_size);
    return fd;
  }
  ::close(fd);
  return -1;
}
}  // namespace

bool readFile(const std::filesystem::path& path, std::vector<uint8_t>& bytes, std::string& error) {
  size_t size = 0;
  const int fd = openRegular(path, size, error);
  if (fd < 0) return false;
  bytes.resize(size);
  for (size_t at = 0; at < size;) {
    const ssize_t n = ::read(fd, bytes.data() + at, size - at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = path.string() + (n < 0 ? ": read failed (" + std::string(std::strerror(errno)) + ")" : ": cut short while read");
      ::close(fd);
      return false;
    }
    at += static_cast<size_t>(n);
  }
  ::close(fd);
  return true;
}

MappedFile::~MappedFile() {
  if (size_ > 0) munmap(const_cast<uint8_t*>(data_), size_);
}

bool MappedFile::open(const std::filesystem::path& path, std::string& error) {
  size_t size = 0;
  const int fd = openRegular(path, size, error);
  if (fd < 0) return false;
  void* p = size > 0 ? mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0) : nullptr;
  const int mapErrno = errno;
  ::close(fd);  // the mapping keeps the file
  if (p == MAP_FAILED) {
    error = path.string() + ": cannot map (" + std::strerror(mapErrno) + ")";
    return false;
  }
  data_ = static_cast<const uint8_t*>(p);
  size_ = size;
  return true;
}

std::filesystem::path partialPath(const std::filesystem::path& path) {
  std::string name = path.stem().string();
  name.insert(0, 1, '.');
  std::filesystem::path tmp = path;
  tmp.replace_filename(name.append(".partial").append(path.extension().string()));
  return tmp;
}

bool writeFileAtomic(const std::filesystem::path& path, std::span<const uint8_t> bytes, std::string& error) {
  const std::filesystem::path tmp = partialPath(path);
  {
    File f(std::fopen(tmp.c_str(), "wb"));
    if (!f) {
      error = path.string() + ": cannot create (" + std::strerror(errno) + ")";
      return false;
    }
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f.get()) == bytes.size() && std::fflush(f.get()) == 0;
    if (!ok) {
      error = path.string() + ": write failed (" + std::strerror(errno) + ")";
      f.reset();
      std::filesystem::remove(tmp);
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    error = path.string() + ": " + ec.message();
    std::filesystem::remove(tmp, ec);
    return false;
  }
  return true;
}

uint64_t fnv1a64(std::span<const uint8_t> bytes) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (uint8_t b : bytes) {
    h ^= b;
    h *= 0x100000001b3ull;
  }
  return h;
}

uint64_t xxh3(std::span<const uint8_t> bytes) { return XXH3_64bits(bytes.data(), bytes.size()); }

}  // namespace ew
