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
bool writeFileAtomic(const std::filesystem::path& path, std::span<const uint8_t> bytes, std::string& error);

// The temporary name writeFileAtomic and the image writer use: ".<stem>.partial<ext>".
std::filesystem::path partialPath(const std::filesystem::path& path);

// FNV-1a, 64 bit: the mesh format's checksum. Not cryptographic; it catches damage.
uint64_t fnv1a64(std::span<const uint8_t> bytes);

}  // namespace ew
