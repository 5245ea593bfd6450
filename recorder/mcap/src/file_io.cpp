#include "file_io.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace maglev::mcap::detail {
namespace {

[[noreturn]] void throw_errno(const char* what, const std::filesystem::path& path) {
  throw std::system_error(errno, std::generic_category(), std::string(what) + " " + path.string());
}

}  // namespace

OutputFile::OutputFile(const std::filesystem::path& path) : path_(path) {
  descriptor_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (descriptor_ < 0) throw_errno("cannot create", path);
}

OutputFile::~OutputFile() {
  if (descriptor_ >= 0) ::close(descriptor_);
}

OutputFile::OutputFile(OutputFile&& other) noexcept
    : descriptor_(std::exchange(other.descriptor_, -1)), path_(std::move(other.path_)) {}

OutputFile& OutputFile::operator=(OutputFile&& other) noexcept {
  if (this != &other) {
    if (descriptor_ >= 0) ::close(descriptor_);
    descriptor_ = std::exchange(other.descriptor_, -1);
    path_ = std::move(other.path_);
  }
  return *this;
}

void OutputFile::write(std::initializer_list<std::span<const std::uint8_t>> pieces) {
  constexpr std::size_t kMaxPieces = 8;
  std::array<iovec, kMaxPieces> vectors{};
  std::size_t count = 0;
  for (const auto& piece : pieces) {
    if (piece.empty()) continue;
    if (count == kMaxPieces) throw std::logic_error("OutputFile::write: too many pieces");
    // iovec wants a mutable pointer; writev only reads through it.
    vectors[count++] = iovec{const_cast<std::uint8_t*>(piece.data()), piece.size()};
  }
  std::size_t first = 0;
  while (first < count) {
    const ssize_t written =
        ::writev(descriptor_, vectors.data() + first, static_cast<int>(count - first));
    if (written < 0) {
      if (errno == EINTR) continue;
      throw_errno("cannot write", path_);
    }
    // Skip what was written; a short write leaves the rest of a piece for the next call.
    auto remaining = static_cast<std::size_t>(written);
    while (first < count && remaining >= vectors[first].iov_len) {
      remaining -= vectors[first].iov_len;
      ++first;
    }
    if (first < count && remaining != 0) {
      vectors[first].iov_base = static_cast<std::uint8_t*>(vectors[first].iov_base) + remaining;
      vectors[first].iov_len -= remaining;
    }
  }
}

void OutputFile::close() {
  if (descriptor_ < 0) return;
  const int descriptor = std::exchange(descriptor_, -1);
  if (::close(descriptor) != 0) throw_errno("cannot close", path_);
}

namespace {
constexpr std::size_t kReadInsteadOfMapBelow = std::size_t{4} << 20;

// Reads exactly `size` bytes (the file may not shrink meanwhile).
void read_all(int descriptor, std::uint8_t* out, std::size_t size,
              const std::filesystem::path& path) {
  std::size_t done = 0;
  while (done < size) {
    const ssize_t got = ::read(descriptor, out + done, size - done);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw_errno("cannot read", path);
    if (got == 0) {
      errno = EIO;
      throw_errno("file shrank while reading", path);
    }
    done += static_cast<std::size_t>(got);
  }
}

struct Descriptor {
  int value;
  ~Descriptor() { ::close(value); }
};
}  // namespace

MappedFile::MappedFile(const std::filesystem::path& path) {
  const Descriptor descriptor{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (descriptor.value < 0) throw_errno("cannot open", path);
  struct stat status {};
  if (::fstat(descriptor.value, &status) != 0) throw_errno("cannot stat", path);
  size_ = static_cast<std::size_t>(status.st_size);
  if (size_ == 0) return;
  if (size_ < kReadInsteadOfMapBelow) {
    copy_ = std::make_unique_for_overwrite<std::uint8_t[]>(size_);
    read_all(descriptor.value, copy_.get(), size_, path);
    data_ = copy_.get();
    return;
  }
  void* const mapping = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, descriptor.value, 0);
  if (mapping == MAP_FAILED) throw_errno("cannot map", path);
  ::madvise(mapping, size_, MADV_SEQUENTIAL);
  data_ = static_cast<const std::uint8_t*>(mapping);
  mapped_ = true;
}  // the mapping outlives the descriptor

MappedFile::~MappedFile() {
  release();
}

MappedFile::MappedFile(MappedFile&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)),
      size_(std::exchange(other.size_, 0)),
      mapped_(std::exchange(other.mapped_, false)),
      copy_(std::move(other.copy_)) {}

MappedFile& MappedFile::operator=(MappedFile&& other) noexcept {
  if (this != &other) {
    release();
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
    mapped_ = std::exchange(other.mapped_, false);
    copy_ = std::move(other.copy_);
  }
  return *this;
}

void MappedFile::release() noexcept {
  if (mapped_) ::munmap(const_cast<std::uint8_t*>(data_), size_);
  copy_.reset();
  data_ = nullptr;
  size_ = 0;
  mapped_ = false;
}

}  // namespace maglev::mcap::detail
