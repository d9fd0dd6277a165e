// cpfg's files (fopen, fprintf, fscanf, fflush, fclose) for one derivation. A file is read
// from the cpfg file's folder; one written goes to the output folder, under a name that may
// not leave it, kept in memory until commit() writes it whole (so that a derivation that
// fails leaves no partial file). Files are numbered from 0 in the order they are opened.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace lsys::derive {

class CpfgFiles {
 public:
  CpfgFiles(std::filesystem::path read_folder, std::filesystem::path write_folder)
      : read_folder_(std::move(read_folder)), write_folder_(std::move(write_folder)) {}
  CpfgFiles(const CpfgFiles&) = delete;
  CpfgFiles& operator=(const CpfgFiles&) = delete;

  // The file's number, or -1 when it cannot be opened (as cpfg). Throws DerivationError for
  // a name that leaves the output folder, or an unknown mode.
  double open(const std::string& name, const std::string& mode);
  void print(double file, const std::string& text);
  // fscanf: the numbers of `format`'s conversions, into values[0 .. max); how many were read,
  // or -1 at the end of the file before the first.
  double scan(double file, const std::string& format, double* values, std::size_t max);
  void close(double file);
  // Writes every file written (each to a temporary file renamed into place).
  void commit();

 private:
  struct File {
    bool open = false, writes = false;
    std::string text;  // what is read, or what is written
    std::size_t at = 0;
    std::filesystem::path path;
  };
  File* find(double file);

  std::filesystem::path read_folder_, write_folder_;
  std::vector<File> files_;
};

}  // namespace lsys::derive
