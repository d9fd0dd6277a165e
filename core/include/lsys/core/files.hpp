// Writing a whole file so that it is never seen half-written: the bytes go to a temporary file
// beside the target (same folder, so the rename is atomic), which is then renamed over it.
#pragma once

#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

namespace lsys::core {

// On failure the temporary is removed, the target is left as it was, and
// std::filesystem::filesystem_error names the target and the cause.
inline void write_file_atomically(const std::string& path, std::string_view bytes) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path temp = target.parent_path() / ("." + target.filename().string() + ".tmp-" +
                                                std::to_string(static_cast<long>(::getpid())));
  auto fail = [&](const char* what, std::error_code ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    if (!ec) ec = std::make_error_code(std::errc::io_error);
    throw fs::filesystem_error(what, target, ec);
  };
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) fail("cannot create a temporary file for", {errno, std::generic_category()});
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) fail("cannot write", {errno, std::generic_category()});
  }
  std::error_code ec;
  fs::rename(temp, target, ec);
  if (ec) fail("cannot rename a temporary file to", ec);
}

}  // namespace lsys::core
