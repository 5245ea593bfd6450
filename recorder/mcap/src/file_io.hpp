#pragma once
// POSIX file access: an output file written with write(2)/writev(2) (no user-space buffering:
// a returned write is in the page cache and survives the process being killed), and a
// read-only memory map.

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <span>

namespace maglev::mcap::detail {

class OutputFile {
 public:
  explicit OutputFile(const std::filesystem::path& path);  // creates or truncates
  ~OutputFile();
  OutputFile(OutputFile&& other) noexcept;
  OutputFile& operator=(OutputFile&& other) noexcept;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Writes all pieces in order (one writev where possible). Throws std::system_error.
  void write(std::initializer_list<std::span<const std::uint8_t>> pieces);
  void write(std::span<const std::uint8_t> bytes) { write({bytes}); }
  void close();  // throws std::system_error if close(2) reports an error
  bool is_open() const noexcept { return descriptor_ >= 0; }

 private:
  int descriptor_ = -1;
  std::filesystem::path path_;
};

// Small files are read into memory instead: mapping and unmapping costs more than copying
// them (TLB shootdowns), which matters for tools that open many small files.
class MappedFile {
 public:
  explicit MappedFile(const std::filesystem::path& path);  // throws std::system_error
  ~MappedFile();
  MappedFile(MappedFile&& other) noexcept;
  MappedFile& operator=(MappedFile&& other) noexcept;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  std::span<const std::uint8_t> bytes() const noexcept { return {data_, size_}; }

 private:
  void release() noexcept;
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  bool mapped_ = false;
  std::unique_ptr<std::uint8_t[]> copy_;  // the bytes of a small file
};

}  // namespace maglev::mcap::detail
