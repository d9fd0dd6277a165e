// The base of every user error the runtime reports (a limit passed, a bad parameter, a bad
// point cloud): the command line maps it to exit status 65. Bugs are other exceptions.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>
#include <string_view>

namespace lsys {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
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

}  // namespace lsys
