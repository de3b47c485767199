#include "file_io.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace ew {

namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;
}  // namespace

bool readFile(const std::filesystem::path& path, std::vector<uint8_t>& bytes, std::string& error) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    error = path.string() + ": is a directory, not a file";
    return false;
  }
  // A FIFO's open would wait for a writer (a DDS or glTF buffer named so hung the loader).
  if (const auto st = std::filesystem::status(path, ec); !ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) {
    error = path.string() + ": not a regular file";
    return false;
  }
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) {
    error = path.string() + ": " + std::strerror(errno);
    return false;
  }
  if (std::fseek(f.get(), 0, SEEK_END) != 0) {
    error = path.string() + ": cannot seek (" + std::strerror(errno) + ")";
    return false;
  }
  const long size = std::ftell(f.get());
  if (size < 0) {
    error = path.string() + ": cannot tell its size";
    return false;
  }
  std::rewind(f.get());
  bytes.resize(static_cast<size_t>(size));
  if (size > 0 && std::fread(bytes.data(), 1, bytes.size(), f.get()) != bytes.size()) {
    error = path.string() + ": read failed";
    return false;
  }
  return true;
}

MappedFile::~MappedFile() {
  if (size_ > 0) munmap(const_cast<uint8_t*>(data_), size_);
}

bool MappedFile::open(const std::filesystem::path& path, std::string& error) {
  // O_NONBLOCK: a FIFO would otherwise block open() until a writer comes (it is refused below as
  // not a regular file); on a regular file the flag changes nothing.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    error = path.string() + ": " + std::strerror(errno);
    return false;
  }
  struct stat st {};
  if (fstat(fd, &st) != 0) {
    error = path.string() + ": " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    error = path.string() + (S_ISDIR(st.st_mode) ? ": is a directory, not a file" : ": not a regular file");
    ::close(fd);
    return false;
  }
  void* p = st.st_size > 0 ? mmap(nullptr, static_cast<size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0) : nullptr;
  const int mapErrno = errno;
  ::close(fd);  // the mapping keeps the file
  if (p == MAP_FAILED) {
    error = path.string() + ": cannot map (" + std::strerror(mapErrno) + ")";
    return false;
  }
  data_ = static_cast<const uint8_t*>(p);
  size_ = static_cast<size_t>(st.st_size);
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

}  // namespace ew
