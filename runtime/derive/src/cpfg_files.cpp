#include "cpfg_files.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "lsys/core/files.hpp"
#include "lsys/derive/derive.hpp"

namespace lsys::derive {

namespace fs = std::filesystem;

namespace {

constexpr std::uint64_t kMaxRead = std::uint64_t{256} << 20;
constexpr std::size_t kMaxFiles = 1000;

// Whether `name` stays inside the folder it is taken relative to.
bool stays_inside(const fs::path& name) {
  if (name.empty() || name.is_absolute() || name.has_root_name()) return false;
  int depth = 0;
  for (const fs::path& part : name) {
    if (part == "..")
      --depth;
    else if (part != ".")
      ++depth;
    if (depth < 0) return false;
  }
  return depth > 0;
}

}  // namespace

double CpfgFiles::open(const std::string& name, const std::string& mode) {
  if (mode.empty() || (mode[0] != 'r' && mode[0] != 'w' && mode[0] != 'a'))
    throw DerivationError(
        fmt::format("fopen(\"{}\", \"{}\"): the mode is \"r\", \"w\" or \"a\"", name, mode));
  const bool writes = mode[0] != 'r';
  if (writes && !stays_inside(name))
    throw DerivationError(fmt::format(
        "fopen(\"{}\", \"{}\"): a file is written inside the output folder ({}), not at {}", name,
        mode, write_folder_.string(), name));
  if (files_.size() >= kMaxFiles) return -1;
  File f;
  f.writes = writes;
  f.path = (writes ? write_folder_ : read_folder_) / name;
  if (!writes || mode[0] == 'a') {
    try {
      f.text = core::read_file(f.path.string(), kMaxRead, "a file fopen reads");
    } catch (const core::ReadError&) {
      if (!writes) return -1;  // cpfg's fopen fails; an appended file starts empty
    }
  }
  f.open = true;
  files_.push_back(std::move(f));
  return static_cast<double>(files_.size() - 1);
}

CpfgFiles::File* CpfgFiles::find(double file) {
  if (!(file >= 0 && file < static_cast<double>(files_.size()))) return nullptr;
  File& f = files_[static_cast<std::size_t>(file)];
  return f.open ? &f : nullptr;
}

void CpfgFiles::print(double file, const std::string& text) {
  if (File* f = find(file); f && f->writes) {
    if (f->text.size() + text.size() > kMaxRead)
      throw DerivationError(
          fmt::format("fprintf: '{}' would pass {} MiB", f->path.string(), kMaxRead >> 20));
    f->text += text;
  }
}

double CpfgFiles::scan(double file, const std::string& format, double* values, std::size_t max) {
  File* f = find(file);
  if (f == nullptr || f->writes) return -1;
  const std::string& in = f->text;
  std::size_t& at = f->at;
  double read = 0;
  for (std::size_t i = 0; i < format.size(); ++i) {
    const char c = format[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      while (at < in.size() && std::isspace(static_cast<unsigned char>(in[at]))) ++at;
    } else if (c == '%' && i + 1 < format.size() && format[i + 1] != '%') {
      while (i + 1 < format.size() && !std::isalpha(static_cast<unsigned char>(format[i + 1]))) ++i;
      while (i + 1 < format.size() && (format[i + 1] == 'l' || format[i + 1] == 'h')) ++i;
      ++i;  // the conversion
      while (at < in.size() && std::isspace(static_cast<unsigned char>(in[at]))) ++at;
      if (at >= in.size()) return read == 0 ? -1 : read;
      char* end = nullptr;
      const double v = std::strtod(in.c_str() + at, &end);
      if (end == in.c_str() + at) return read;
      at = static_cast<std::size_t>(end - in.c_str());
      if (static_cast<std::size_t>(read) < max) values[static_cast<std::size_t>(read)] = v;
      ++read;
    } else {
      if (c == '%') ++i;
      if (at >= in.size() || in[at] != format[i]) return read == 0 && at >= in.size() ? -1 : read;
      ++at;
    }
  }
  return read;
}

void CpfgFiles::close(double file) {
  if (File* f = find(file)) f->open = false;
}

void CpfgFiles::commit() {
  for (const File& f : files_) {
    if (!f.writes) continue;
    try {
      core::write_file_atomically(f.path.string(), f.text);
    } catch (const core::IoError& e) {
      throw DerivationError(fmt::format("fopen: {}", e.what()));
    }
  }
  files_.clear();
}

}  // namespace lsys::derive
