#include <cstdio>
#include <string_view>

#include "cpfg_random.hpp"

namespace lsys::derive {

std::string cpfg_format(const std::string& format, const double* values, std::uint32_t n) {
  std::string out;
  std::uint32_t used = 0;
  for (std::size_t i = 0; i < format.size(); ++i) {
    if (format[i] != '%') {
      out += format[i];
      continue;
    }
    std::size_t j = i + 1;
    while (j < format.size() &&
           std::string_view("-+ #0123456789.lhLqjzt").find(format[j]) != std::string_view::npos)
      ++j;
    if (j >= format.size()) break;
    const char conversion = format[j];
    if (conversion == '%') {
      out += '%';
      i = j;
      continue;
    }
    std::string spec;
    for (std::size_t k = i; k < j; ++k)
      if (std::string_view("lhLqjzt").find(format[k]) == std::string_view::npos) spec += format[k];
    const double v = used < n ? values[used++] : 0;
    char buffer[512];
    if (std::string_view("diouxXc").find(conversion) != std::string_view::npos) {
      spec += "ll";
      spec += conversion == 'c' ? 'd' : conversion;
      const double whole = std::isfinite(v) && std::fabs(v) < 1e18 ? v : 0;
      std::snprintf(buffer, sizeof buffer, spec.c_str(), static_cast<long long>(whole));
    } else {
      spec +=
          std::string_view("feEgGaA").find(conversion) != std::string_view::npos ? conversion : 'g';
      std::snprintf(buffer, sizeof buffer, spec.c_str(), v);
    }
    out += buffer;
    i = j;
  }
  return out;
}

}  // namespace lsys::derive
