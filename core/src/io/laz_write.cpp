// LAZ writing (see laz_write.hpp).
#include "laz_write.hpp"

#include <algorithm>
#include <array>
#include <optional>

#include "las.hpp"
#include "laz_codec.hpp"
#include "laz_items.hpp"
#include "laz_items14.hpp"
#include "laz_point14.hpp"

namespace lsys::core::io {
std::string laszip_record(const LazItems& items) {
  std::string payload;
  put_le(payload, items.point14 ? kLayeredChunked : kPointwiseChunked);
  put_le<std::uint16_t>(payload, 0);  // coder: arithmetic
  payload += '\x02', payload += '\x02';
  put_le<std::uint16_t>(payload, 0);  // LASzip 2.2.0
  put_le<std::uint32_t>(payload, 0);  // options
  put_le<std::uint32_t>(payload, items.variable ? kVariableChunks : items.chunk_size);
  put_le<std::int64_t>(payload, -1), put_le<std::int64_t>(payload, -1);  // no special EVLRs
  std::vector<std::array<std::uint16_t, 2>> list;
  const auto extra = static_cast<std::uint16_t>(items.extra);
  if (items.point14) {
    list.push_back({kPoint14, 30});
    if (items.rgb)
      list.push_back(items.nir ? std::array<std::uint16_t, 2>{kRgbNir14, 8}
                               : std::array<std::uint16_t, 2>{kRgb14, 6});
    if (extra > 0) list.push_back({kByte14, extra});
  } else {
    list.push_back({kPoint10, 20});
    if (items.gps_time) list.push_back({kGpsTime11, 8});
    if (items.rgb) list.push_back({kRgb12, 6});
    if (extra > 0) list.push_back({kByte, extra});
  }
  put_le<std::uint16_t>(payload, static_cast<std::uint16_t>(list.size()));
  for (const auto& [type, size] : list) {
    put_le<std::uint16_t>(payload, type), put_le<std::uint16_t>(payload, size);
    put_le(payload, items.point14 ? kLayeredVersion : kItemVersion);
  }
  std::string b;
  put_le<std::uint16_t>(b, 0);
  b += std::string(kLaszipUser).append(16 - kLaszipUser.size(), '\0');
  put_le(b, kLaszipRecord);
  put_le<std::uint16_t>(b, static_cast<std::uint16_t>(payload.size()));
  b += std::string("lsys LAZ").append(24, '\0');
  return b + payload;
}

namespace {

// A chunk of `count` records from `rec`, after its raw first point: one stream of the items
// point after point (even a chunk of one point holds one: a decoder starts it after the first
// point).
void pointwise_chunk(const unsigned char* rec, std::size_t count, const LazItems& items,
                     std::string& b) {
  const std::size_t record = items.record(), rgb_at = items.rgb_at(), extra_at = items.extra_at();
  Point10Encoder point;
  std::optional<GpsTimeEncoder> gps;
  std::optional<RgbEncoder> colour;
  std::optional<ByteEncoder> extra;
  point.start(rec);
  if (items.gps_time) gps.emplace().start(rec + 20);
  if (items.rgb) colour.emplace().start(rec + rgb_at);
  if (items.extra > 0) extra.emplace(items.extra).start(rec + extra_at);
  ArithmeticEncoder e;
  for (std::size_t i = 1; i < count; ++i) {
    const unsigned char* p = rec + i * record;
    point.write(e, p);
    if (gps) gps->write(e, p + 20);
    if (colour) colour->write(e, p + rgb_at);
    if (extra) extra->write(e, p + extra_at);
  }
  const std::vector<unsigned char> coded = e.done();
  b.append(coded.begin(), coded.end());
}

// The layers of a chunk (point formats 6 to 8): the number of points, each layer's size, then
// the layers; a layer no point changes is left out.
void layered_chunk(const unsigned char* rec, std::size_t count, const LazItems& items,
                   std::string& b) {
  const std::size_t record = items.record(), rgb_at = items.rgb_at(), extra_at = items.extra_at();
  const unsigned first_channel = (rec[15] >> 4) & 3;
  Point14Encoder point;
  std::optional<Colour14Encoder> colour;
  std::optional<Byte14Encoder> extra;
  point.start(rec);
  if (items.rgb) colour.emplace(items.nir).start(rec + rgb_at, first_channel);
  if (items.extra > 0) extra.emplace(items.extra).start(rec + extra_at, first_channel);
  for (std::size_t i = 1; i < count; ++i) {
    const unsigned char* p = rec + i * record;
    const unsigned channel = point.write(p);
    if (colour) colour->write(p + rgb_at, channel);
    if (extra) extra->write(p + extra_at, channel);
  }
  std::vector<std::vector<unsigned char>> layers;
  for (auto& l : point.done()) layers.push_back(std::move(l));
  if (colour)
    for (auto& l : colour->done()) layers.push_back(std::move(l));
  if (extra)
    for (auto& l : extra->done()) layers.push_back(std::move(l));
  put_le<std::uint32_t>(b, static_cast<std::uint32_t>(count));
  for (const auto& l : layers) put_le<std::uint32_t>(b, static_cast<std::uint32_t>(l.size()));
  for (const auto& l : layers) b.append(l.begin(), l.end());
}

}  // namespace

std::string laz_points(const std::string& records, const LazItems& items, std::size_t start) {
  const std::size_t record = items.record();
  const auto* r = reinterpret_cast<const unsigned char*>(records.data());
  const std::size_t n = records.size() / record;
  std::string b(8, '\0');  // the chunk table's offset, once known
  std::vector<std::uint32_t> points, bytes;
  for (std::size_t first = 0, k = 0; first < n; first += points.back(), ++k) {
    const std::size_t left = n - first;
    points.push_back(static_cast<std::uint32_t>(std::min<std::size_t>(
        items.variable && k < items.chunks.size() ? items.chunks[k] : items.chunk_size, left)));
    const std::size_t count = points.back();
    const unsigned char* rec = r + first * record;
    const std::size_t at = b.size();
    b.append(reinterpret_cast<const char*>(rec), record);
    if (items.point14)
      layered_chunk(rec, count, items, b);
    else
      pointwise_chunk(rec, count, items, b);
    bytes.push_back(static_cast<std::uint32_t>(b.size() - at));
  }
  const std::uint64_t table = start + b.size();
  for (std::size_t i = 0; i < 8; ++i) b[i] = static_cast<char>((table >> (8 * i)) & 0xFF);
  put_le<std::uint32_t>(b, 0);
  put_le<std::uint32_t>(b, static_cast<std::uint32_t>(bytes.size()));
  ArithmeticEncoder e;
  IntegerCoder ic(32, 2);
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    if (items.variable)
      ic.compress(e, k ? static_cast<std::int32_t>(points[k - 1]) : 0,
                  static_cast<std::int32_t>(points[k]), 0);
    ic.compress(e, k ? static_cast<std::int32_t>(bytes[k - 1]) : 0,
                static_cast<std::int32_t>(bytes[k]), 1);
  }
  const std::vector<unsigned char> coded = e.done();
  b.append(coded.begin(), coded.end());
  return b;
}

}  // namespace lsys::core::io
