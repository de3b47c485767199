// Whole-file reads and atomic writes: a write goes to a temporary file beside the target and is
// renamed into place, so a failure never leaves a partial file.
#pragma once
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace ew {

// One read of the whole file. Returns false and sets `error` (naming the file) on failure.
bool readFile(const std::filesystem::path& path, std::vector<uint8_t>& bytes, std::string& error);
// The whole file mapped read-only: no copy into a buffer, and the kernel maps the page cache 64 KiB a fault
// where a read into fresh memory faults every 4 KiB page (the museum's meshes, 19 MB, load in
// half the time). An empty file gives no bytes. Returns false and sets `error` (naming the file)
// on failure. A file cut short by another process while mapped would fault (SIGBUS) on access.
class MappedFile {
public:
  MappedFile() = default;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile();
  bool open(const std::filesystem::path& path, std::string& error);
  std::span<const uint8_t> bytes() const { return {data_, size_}; }

private:
  const uint8_t* data_ = nullptr;
  size_t size_ = 0;
};
bool writeFileAtomic(const std::filesystem::path& path, std::span<const uint8_t> bytes, std::string& error);

// The temporary name writeFileAtomic and the image writer use: ".<stem>.partial<ext>".
std::filesystem::path partialPath(const std::filesystem::path& path);

// FNV-1a, 64 bit, for short keys. Not cryptographic.
uint64_t fnv1a64(std::span<const uint8_t> bytes);
// XXH3, 64 bit, seed 0 (libxxhash): the mesh format's checksum, at memory speed. Not
// cryptographic; it catches damage.
uint64_t xxh3(std::span<const uint8_t> bytes);

}  // namespace ew
