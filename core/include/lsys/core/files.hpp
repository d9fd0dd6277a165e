// Output files that are never seen half-written, and whole-file reads with a size limit.
//
// An output is written to a temporary file beside its target (the same folder, so that the
// rename is atomic), named ".NAME.tmp-PID-THREAD" so that concurrent writers of one target,
// in other processes or threads, never share one. The temporary is created exclusively (never
// through a link, nor into a file someone made in between), flushed and closed with every
// error checked, then renamed over the target. On any failure the temporary is removed, the
// target is left as it was, and core::IoError says "cannot write 'TARGET': why".
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <string_view>

#include "lsys/core/error.hpp"

namespace lsys::core {

// One output being written: its temporary is open from construction to close(); commit()
// renames it over the target. Destroyed uncommitted (a failure, an exception), it removes
// the temporary. Every member that fails throws IoError.
class AtomicFile {
 public:
  explicit AtomicFile(std::string target);
  AtomicFile(AtomicFile&& other) noexcept;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  AtomicFile& operator=(AtomicFile&&) = delete;
  ~AtomicFile();

  // The open temporary, for writers that produce their output in pieces.
  std::FILE* stream() const { return file_; }
  void write(std::string_view bytes);
  // Flushes and closes the temporary, checking both and every write before them;
  // a second call does nothing.
  void close();
  // Closes the temporary if it is open, then renames it over the target.
  void commit();

 private:
  [[noreturn]] void fail(const std::string& why);

  std::string target_, temporary_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

// Writes `path` through `write`, which gets the open temporary. What `write` throws
// propagates (the temporary removed), a std::system_error (a failed write of fmt or of a
// stream) as an IoError.
void write_atomically(const std::string& path, const std::function<void(std::FILE*)>& write);

// Writes `bytes` as the whole content of `path`.
void write_file_atomically(const std::string& path, std::string_view bytes);

// A file that cannot be read whole: "cannot read 'PATH': REASON", the reason kept apart for
// callers that name the file themselves (a diagnostic of an include, say).
struct ReadError : IoError {
  ReadError(const std::string& path, const std::string& why);
  std::string reason;
};

// The whole content of `path`, which may be any file that can be read to its end (a pipe,
// say), but not a folder. Past `max_bytes` it stops with the reason "larger than 64 MiB, the
// limit of LIMIT_OF" (so that /dev/zero does not fill the memory).
std::string read_file(const std::string& path, std::uint64_t max_bytes, std::string_view limit_of);

}  // namespace lsys::core
