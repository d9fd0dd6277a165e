// Core's atomic output file and bounded read: what a write leaves behind when it works and
// when it fails (only the target, or the target as it was), and the reasons a read gives.
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include <doctest/doctest.h>
#include <fmt/format.h>

#include "lsys/core/files.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using lsys::core::AtomicFile;
using lsys::core::IoError;
using lsys::core::read_file;
using lsys::core::ReadError;
using lsys::core::write_atomically;
using lsys::core::write_file_atomically;

namespace {

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

std::string slurp(const fs::path& p) {
  return read_file(p.string(), std::uint64_t{1} << 30, "a test file");
}

// The message of the IoError `write` throws, or "" when it throws nothing.
template <class Write>
std::string io_error(Write write) {
  try {
    write();
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("files: a whole-bytes write leaves only the target, replacing what was there") {
  const fs::path dir = lsys::test::fresh_dir("files-bytes");
  const std::string target = (dir / "out.txt").string();
  write_file_atomically(target, "first");
  write_file_atomically(target, std::string("second\0with a zero", 18));
  CHECK(slurp(target) == std::string("second\0with a zero", 18));
  write_file_atomically((dir / "empty").string(), "");
  CHECK(slurp(dir / "empty").empty());
  CHECK(listing(dir) == std::set<std::string>{"out.txt", "empty"});
  fs::remove_all(dir);
}

TEST_CASE("files: a streaming write gets the open temporary and writes in pieces") {
  const fs::path dir = lsys::test::fresh_dir("files-stream");
  const std::string target = (dir / "pieces.csv").string();
  write_atomically(target, [](std::FILE* f) {
    for (int i = 0; i < 3; ++i) fmt::print(f, "{},", i);
    std::fputs("end\n", f);
  });
  CHECK(slurp(target) == "0,1,2,end\n");
  CHECK(listing(dir) == std::set<std::string>{"pieces.csv"});
  fs::remove_all(dir);
}

TEST_CASE("files: a failed write leaves the target as it was and no temporary") {
  const fs::path dir = lsys::test::fresh_dir("files-fail");
  const std::string target = (dir / "keep.txt").string();
  write_file_atomically(target, "old");

  // The writer throws half-way: what it throws comes out, the old content stays.
  CHECK_THROWS_AS(write_atomically(target,
                                   [](std::FILE* f) {
                                     std::fputs("half", f);
                                     throw std::invalid_argument("stop");
                                   }),
                  std::invalid_argument);
  CHECK(slurp(target) == "old");

  // Committed never: the temporary goes with the object.
  {
    AtomicFile out(target);
    out.write("abandoned");
    out.close();
    out.close();  // once closed, closing again does nothing
  }
  CHECK(slurp(target) == "old");
  CHECK(listing(dir) == std::set<std::string>{"keep.txt"});

  // A folder that does not exist: the message names the target.
  const std::string missing = (dir / "no" / "such" / "file").string();
  CHECK(
      io_error([&] {
        write_file_atomically(missing, "x");
      }).starts_with(fmt::format("cannot write '{}': cannot create the temporary file", missing)));

  // The target is a folder: the temporary is written, the rename fails, the temporary goes.
  fs::create_directory(dir / "folder");
  const std::string folder = (dir / "folder").string();
  CHECK(io_error([&] {
          write_file_atomically(folder, "x");
        }).starts_with(fmt::format("cannot write '{}': cannot rename", folder)));
  CHECK(listing(dir) == std::set<std::string>{"keep.txt", "folder"});
  fs::remove_all(dir);
}

TEST_CASE("files: a system error of a streaming writer is an IoError naming the target") {
  const fs::path dir = lsys::test::fresh_dir("files-system");
  const std::string target = (dir / "full.txt").string();
  const std::string error = io_error([&] {
    write_atomically(target, [](std::FILE*) {
      throw std::system_error(std::make_error_code(std::errc::no_space_on_device));
    });
  });
  CHECK(error.starts_with(fmt::format("cannot write '{}': ", target)));
  CHECK(listing(dir).empty());
  fs::remove_all(dir);
}

TEST_CASE("files: threads writing one target never mix their bytes") {
  const fs::path dir = lsys::test::fresh_dir("files-threads");
  const std::string target = (dir / "shared.txt").string();
  constexpr int kThreads = 4;
  constexpr std::size_t kBytes = 1 << 20;  // large enough that the writes overlap in time
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int round = 0; round < 3; ++round) {
        write_file_atomically(target, std::string(kBytes, static_cast<char>('a' + t)));
      }
    });
  }
  for (std::thread& t : threads) t.join();
  const std::string bytes = slurp(target);
  REQUIRE(bytes.size() == kBytes);
  CHECK(bytes.find_first_not_of(bytes[0]) == std::string::npos);
  CHECK(listing(dir) == std::set<std::string>{"shared.txt"});
  fs::remove_all(dir);
}

TEST_CASE("files: a bounded read gives the bytes or the reason") {
  const fs::path dir = lsys::test::fresh_dir("files-read");
  const std::string path = (dir / "k.bin").string();
  write_file_atomically(path, std::string(1024, 'k'));
  CHECK(read_file(path, 1024, "a test file") == std::string(1024, 'k'));

  auto reason = [](const std::string& p, std::uint64_t max) {
    try {
      read_file(p, max, "a test file");
    } catch (const ReadError& e) {
      CHECK(std::string(e.what()) == fmt::format("cannot read '{}': {}", p, e.reason));
      return e.reason;
    }
    return std::string();
  };
  CHECK(reason(path, 1023) == "larger than 1023 bytes, the limit of a test file");
  CHECK(reason(path, 512) == "larger than 512 bytes, the limit of a test file");
  CHECK(reason(dir.string(), 1024) == "it is a folder");
  CHECK(reason((dir / "missing").string(), 1024) == "No such file or directory");
  if (fs::exists("/dev/zero")) {
    CHECK(reason("/dev/zero", std::uint64_t{3} << 20) ==
          "larger than 3 MiB, the limit of a test file");
  }
  fs::remove_all(dir);
}
