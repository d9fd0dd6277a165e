// The atomic output file and the bounded whole-file read: see files.hpp.
#include "lsys/core/files.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <system_error>
#include <thread>
#include <utility>

#include <fmt/format.h>

namespace lsys::core {

namespace fs = std::filesystem;

namespace {

// A hidden name beside the target, unique per process and thread.
std::string temporary_for(const std::string& target) {
  const fs::path path(target);
  const std::size_t thread = std::hash<std::thread::id>{}(std::this_thread::get_id());
  const std::string name = fmt::format(".{}.tmp-{}-{:x}", path.filename().string(),
                                       static_cast<long>(::getpid()), thread);
  return (path.parent_path() / name).string();
}

// The message of errno, or of an I/O error when a failed call left errno unset.
std::string system_message(int error) {
  return std::strerror(error != 0 ? error : EIO);
}

}  // namespace

AtomicFile::AtomicFile(std::string target)
    : target_(std::move(target)), temporary_(temporary_for(target_)) {
  std::error_code ignored;
  fs::remove(temporary_, ignored);  // a stale temporary of a crashed run with the same pid
  // "x": never follow a link or reuse a file someone created in between.
  file_ = std::fopen(temporary_.c_str(), "wbx");
  if (file_ == nullptr) {
    fail(fmt::format("cannot create the temporary file '{}': {}", temporary_,
                     system_message(errno)));
  }
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : target_(std::move(other.target_)),
      temporary_(std::move(other.temporary_)),
      file_(std::exchange(other.file_, nullptr)),
      committed_(std::exchange(other.committed_, true)) {}

AtomicFile::~AtomicFile() {
  if (file_ != nullptr) std::fclose(file_);
  if (committed_) return;
  std::error_code ignored;
  fs::remove(temporary_, ignored);
}

void AtomicFile::fail(const std::string& why) {
  throw IoError(fmt::format("cannot write '{}': {}", target_, why));
}

void AtomicFile::write(std::string_view bytes) {
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    fail(
        fmt::format("cannot write the temporary file '{}': {}", temporary_, system_message(errno)));
  }
}

void AtomicFile::close() {
  if (file_ == nullptr) return;
  int error = 0;
  bool ok = std::ferror(file_) == 0;  // a write of a streaming writer that failed unchecked
  if (!ok) error = errno;
  if (std::fflush(file_) != 0 && ok) {
    ok = false;
    error = errno;
  }
  if (std::fclose(std::exchange(file_, nullptr)) != 0 && ok) {
    ok = false;
    error = errno;
  }
  if (!ok) {
    fail(
        fmt::format("cannot write the temporary file '{}': {}", temporary_, system_message(error)));
  }
}

void AtomicFile::commit() {
  close();
  std::error_code ec;
  fs::rename(temporary_, target_, ec);
  if (ec) fail(fmt::format("cannot rename '{}' to '{}': {}", temporary_, target_, ec.message()));
  committed_ = true;
}

void write_atomically(const std::string& path, const std::function<void(std::FILE*)>& write) {
  AtomicFile out(path);
  try {
    write(out.stream());
  } catch (const std::system_error& e) {
    throw IoError(fmt::format("cannot write '{}': {}", path, e.what()));
  }
  out.commit();
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  AtomicFile out(path);
  out.write(bytes);
  out.commit();
}

namespace {

// "64 MiB", "3 KiB" or "1000 bytes": a limit as it is usually given.
std::string size_text(std::uint64_t bytes) {
  constexpr const char* kUnits[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
  std::size_t unit = 0;
  while (unit + 1 < std::size(kUnits) && bytes >= 1024 && bytes % 1024 == 0) {
    bytes /= 1024;
    ++unit;
  }
  return fmt::format("{} {}", bytes, kUnits[unit]);
}

struct Closer {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

ReadError::ReadError(const std::string& path, const std::string& why)
    : IoError(fmt::format("cannot read '{}': {}", path, why)), reason(why) {}

std::string read_file(const std::string& path, std::uint64_t max_bytes, std::string_view limit_of) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw ReadError(path, "it is a folder");
  const std::unique_ptr<std::FILE, Closer> file(std::fopen(path.c_str(), "rb"));
  if (file == nullptr) throw ReadError(path, system_message(errno));
  std::string bytes;
  constexpr std::size_t kChunk = std::size_t{1} << 16;  // one read call per 64 KiB
  char buffer[kChunk];
  std::size_t n;
  while ((n = std::fread(buffer, 1, kChunk, file.get())) > 0) {
    bytes.append(buffer, n);
    if (bytes.size() > max_bytes) {
      throw ReadError(
          path, fmt::format("larger than {}, the limit of {}", size_text(max_bytes), limit_of));
    }
  }
  if (std::ferror(file.get()) != 0) throw ReadError(path, system_message(errno));
  return bytes;
}

}  // namespace lsys::core
