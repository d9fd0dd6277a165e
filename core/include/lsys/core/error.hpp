// The three kinds of error every library of lsys throws, and nothing else escapes them: bad
// input (exit status 65 on the command line), a file that cannot be read or written (74), and
// a bug in lsys (70). The command line maps each to its status; libraries derive their own
// error types from these so that a caller can catch one stage's errors.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>
#include <string_view>

namespace lsys::core {

// Bad input: a .lsys error, a malformed point cloud, a limit passed, a value that is not finite.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A file that cannot be opened, read, created or renamed.
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A broken invariant of lsys itself.
struct InternalError : std::logic_error {
  using std::logic_error::logic_error;
};

// A control byte other than a tab: never in text, and shown as '?' when a message quotes input.
inline bool is_control(char c) {
  const auto u = static_cast<unsigned char>(c);
  return (u < 0x20 && c != '\t') || u == 0x7f;
}

// A piece of input quoted in a message: in single quotes, cut after `max` bytes with "...",
// control bytes (of a binary file) shown as '?'.
inline std::string quoted(std::string_view text, std::size_t max = 40) {
  std::string shown(text.substr(0, max));
  std::replace_if(shown.begin(), shown.end(), is_control, '?');
  return "'" + shown + (text.size() > max ? "...'" : "'");
}

}  // namespace lsys::core
