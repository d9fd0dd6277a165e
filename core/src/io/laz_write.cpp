// LAZ writing (see laz_write.hpp).
#include "laz_write.hpp"

#include <algorithm>
#include <optional>

#include "laz_codec.hpp"
#include "laz_items.hpp"

namespace lsys::core::io {
namespace {

template <class T>
void put(std::string& b, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i)
    b += static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFF);
}

constexpr std::uint16_t kPoint10 = 6, kRgb12 = 8, kVersion = 2;

}  // namespace

std::string laszip_record(bool rgb, std::uint32_t chunk_size) {
  std::string payload;
  put<std::uint16_t>(payload, 2);  // compressor: pointwise chunked
  put<std::uint16_t>(payload, 0);  // coder: arithmetic
  payload += '\x02', payload += '\x02';
  put<std::uint16_t>(payload, 0);  // LASzip 2.2.0
  put<std::uint32_t>(payload, 0);  // options
  put<std::uint32_t>(payload, chunk_size);
  put<std::int64_t>(payload, -1), put<std::int64_t>(payload, -1);  // no special EVLRs
  put<std::uint16_t>(payload, rgb ? 2 : 1);
  put<std::uint16_t>(payload, kPoint10), put<std::uint16_t>(payload, 20);
  put<std::uint16_t>(payload, kVersion);
  if (rgb) {
    put<std::uint16_t>(payload, kRgb12), put<std::uint16_t>(payload, 6);
    put<std::uint16_t>(payload, kVersion);
  }
  std::string b;
  put<std::uint16_t>(b, 0);
  b += std::string("laszip encoded").append(2, '\0');
  put<std::uint16_t>(b, 22204);
  put<std::uint16_t>(b, static_cast<std::uint16_t>(payload.size()));
  b += std::string("lsys LAZ").append(24, '\0');
  return b + payload;
}

std::string laz_points(const std::string& records, std::size_t record, bool rgb,
                       std::uint32_t chunk_size, std::size_t start) {
  const auto* r = reinterpret_cast<const unsigned char*>(records.data());
  const std::size_t n = records.size() / record;
  std::string b(8, '\0');  // the chunk table's offset, once known
  std::vector<std::uint32_t> bytes;
  for (std::size_t first = 0; first < n; first += chunk_size) {
    const std::size_t count = std::min<std::size_t>(chunk_size, n - first);
    const unsigned char* rec = r + first * record;
    const std::size_t at = b.size();
    b.append(reinterpret_cast<const char*>(rec), record);
    Point10Encoder point;
    std::optional<RgbEncoder> colour;
    point.start(rec);
    if (rgb) colour.emplace().start(rec + 20);
    if (count > 1) {
      ArithmeticEncoder e;
      for (std::size_t i = 1; i < count; ++i) {
        point.write(e, rec + i * record);
        if (colour) colour->write(e, rec + i * record + 20);
      }
      const std::vector<unsigned char> coded = e.done();
      b.append(coded.begin(), coded.end());
    }
    bytes.push_back(static_cast<std::uint32_t>(b.size() - at));
  }
  const std::uint64_t table = start + b.size();
  for (int i = 0; i < 8; ++i)
    b[static_cast<std::size_t>(i)] = static_cast<char>((table >> (8 * i)) & 0xFF);
  put<std::uint32_t>(b, 0);
  put<std::uint32_t>(b, static_cast<std::uint32_t>(bytes.size()));
  ArithmeticEncoder e;
  IntegerCoder ic(32, 2);
  std::int32_t previous = 0;
  for (const std::uint32_t size : bytes) {
    ic.compress(e, previous, static_cast<std::int32_t>(size), 1);
    previous = static_cast<std::int32_t>(size);
  }
  const std::vector<unsigned char> coded = e.done();
  b.append(coded.begin(), coded.end());
  return b;
}

}  // namespace lsys::core::io
