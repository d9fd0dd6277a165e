// The LAZ reader: LAS files whose points LASzip compressed, point data formats 0 to 3 (the
// POINT10, GPSTIME11, RGB12 and BYTE items of version 2, point after point) and 6 to 8 (the
// POINT14, RGB14, RGBNIR14 and BYTE14 items of version 3, in layers), in chunks of a fixed or
// variable size. The LASzip record (user "laszip encoded", record 22204) lists the items; the chunk
// table, itself arithmetic-coded, gives each chunk's bytes (and points, when variable). The
// chunks are decoded in parallel, a batch at a time, and their records handed to the sink in
// file order as the LAS reader's. Messages read `path: header: what`, `path: chunk N: what`.
#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "las.hpp"
#include "laz_codec.hpp"
#include "laz_format.hpp"
#include "laz_items.hpp"
#include "laz_items14.hpp"
#include "laz_point14.hpp"
#include "lsys/core/parallel.hpp"

namespace lsys::core::io {
namespace {

// Chunks decoded at once: two a thread.
constexpr unsigned kChunksPerThread = 2;

[[noreturn]] void bad(const std::string& path, const std::string& what) {
  fail(fmt::format("{}: header: {}", path, what));
}

// What the LASzip record says: the items of a record, and the chunks' size.
LazItems laszip_items(std::string_view bytes, const LasHeader& h, const std::string& path) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::uint64_t vlrs = uint_at(b + 100, 4);
  std::uint64_t at = h.header_size;
  for (std::uint64_t v = 0; v < vlrs; ++v) {
    if (at + kVlrHeader > h.start)
      bad(path, fmt::format("variable-length record {} runs into the points", v + 1));
    const std::string_view user(reinterpret_cast<const char*>(b + at + 2), 16);
    const std::uint64_t record = uint_at(b + at + 18, 2), length = uint_at(b + at + 20, 2);
    const unsigned char* p = b + at + kVlrHeader;
    at += kVlrHeader + length;
    if (user.substr(0, user.find('\0')) != kLaszipUser || record != kLaszipRecord) continue;
    if (at > h.start || length < 34) bad(path, "the LASzip record is cut short");
    const std::uint64_t compressor = uint_at(p, 2), coder = uint_at(p + 2, 2);
    if (compressor != kPointwiseChunked && compressor != kLayeredChunked)
      bad(path, fmt::format("LASzip compressor {} is not read (only pointwise chunked, 2, and "
                            "layered chunked, 3)",
                            compressor));
    const bool layered = compressor == kLayeredChunked;
    if (coder != 0)
      bad(path, fmt::format("LASzip coder {} is not read (only the arithmetic coder, 0)", coder));
    LazItems l;
    l.point14 = layered;
    l.chunk_size = static_cast<std::uint32_t>(uint_at(p + 12, 4));
    l.variable = l.chunk_size == kVariableChunks;
    const std::uint64_t items = uint_at(p + 32, 2);
    if (length < 34 + 6 * items) bad(path, "the LASzip record's item list is cut short");
    std::size_t size = 0;
    for (std::uint64_t i = 0; i < items; ++i) {
      const unsigned char* item = p + 34 + 6 * i;
      const std::uint64_t type = uint_at(item, 2), bytes_of = uint_at(item + 2, 2),
                          version = uint_at(item + 4, 2);
      const bool known =
          layered ? (type == kPoint14 && bytes_of == 30 && i == 0) ||
                        ((type == kRgb14 || type == kRgbNir14) &&
                         bytes_of == (type == kRgb14 ? 6 : 8) && size == 30) ||
                        (type == kByte14 && bytes_of > 0 && l.extra == 0 && size >= 30)
                  : (type == kPoint10 && bytes_of == 20 && i == 0) ||
                        (type == kGpsTime11 && bytes_of == 8 && size == 20) ||
                        (type == kRgb12 && bytes_of == 6 && !l.rgb && l.extra == 0 && size >= 20) ||
                        (type == kByte && bytes_of > 0 && l.extra == 0 && size >= 20);
      if (!known)
        bad(path, fmt::format("LASzip item {} (type {}, {} bytes) is not read: point formats 0 to "
                              "3 and 6 to 8 are",
                              i + 1, type, bytes_of));
      const std::uint64_t wanted = layered ? kLayeredVersion : kItemVersion;
      if (version != wanted)
        bad(path, fmt::format("LASzip item {} is of version {}; version {} is read", i + 1, version,
                              wanted));
      if (type == kGpsTime11) l.gps_time = true;
      if (type == kRgb12 || type == kRgb14 || type == kRgbNir14) l.rgb = true;
      if (type == kRgbNir14) l.nir = true;
      if (type == kByte || type == kByte14) l.extra = bytes_of;
      size += bytes_of;
    }
    if (size != h.record)
      bad(path, fmt::format("the LASzip items make {} bytes a point, the header says {}", size,
                            h.record));
    const bool matches = layered
                             ? (h.format == 6 && !l.rgb) || (h.format == 7 && l.rgb && !l.nir) ||
                                   (h.format == 8 && l.nir)
                             : h.format <= 3 && l.gps_time == (h.format == 1 || h.format == 3) &&
                                   l.rgb == (h.format == 2 || h.format == 3);
    if (!matches)
      bad(path, fmt::format("LASzip items do not match point format {} (formats 0 to 3 and 6 to "
                            "8 are read)",
                            h.format));
    return l;
  }
  bad(path, "the points are compressed but there is no LASzip record");
}

// Each chunk's first byte and point count.
struct Chunk {
  std::uint64_t begin = 0, end = 0, points = 0;
};

std::vector<Chunk> chunk_table(std::string_view bytes, const LasHeader& h, const LazItems& l,
                               const std::string& path) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  if (h.start + 8 > bytes.size()) bad(path, "the file ends before the chunk table's offset");
  std::uint64_t table = uint_at(b + h.start, 8);
  if (table == ~std::uint64_t{0} && bytes.size() >= 8) table = uint_at(b + bytes.size() - 8, 8);
  if (table < h.start + 8 || table + 8 > bytes.size())
    bad(path,
        fmt::format("the chunk table's offset {} lies outside the points (the file is cut short?)",
                    table));
  if (uint_at(b + table, 4) != 0)
    bad(path, fmt::format("unknown chunk table version {}", uint_at(b + table, 4)));
  const std::uint64_t count = uint_at(b + table + 4, 4);
  const bool variable = l.variable;
  if (!variable && l.chunk_size == 0) bad(path, "the LASzip chunk size is 0");
  const std::uint64_t expected = variable ? count : (h.count + l.chunk_size - 1) / l.chunk_size;
  if (count != expected)
    bad(path, fmt::format("the chunk table lists {} chunks; {} points in chunks of {} make {}",
                          count, h.count, l.chunk_size, expected));
  std::vector<Chunk> chunks(static_cast<std::size_t>(count));
  try {
    ArithmeticDecoder d(b + table + 8, b + bytes.size());
    IntegerCoder ic(32, 2);
    std::uint64_t at = h.start + 8, left = h.count;
    std::int32_t points = 0, size = 0;
    for (std::uint64_t i = 0; i < count; ++i) {
      Chunk& c = chunks[i];
      if (variable) points = ic.decompress(d, points, 0);
      size = ic.decompress(d, size, 1);
      c.points = variable ? static_cast<std::uint32_t>(points)
                          : std::min<std::uint64_t>(l.chunk_size, left);
      c.begin = at;
      c.end = at + static_cast<std::uint32_t>(size);
      if (c.points > left || c.end > table)
        bad(path,
            fmt::format("the chunk table's chunk {} ({} points, {} bytes) runs past the points",
                        i + 1, c.points, static_cast<std::uint32_t>(size)));
      left -= c.points;
      at = c.end;
    }
    if (left != 0)
      bad(path, fmt::format("the chunk table's chunks hold {} points, the header says {}",
                            h.count - left, h.count));
  } catch (const LazCorrupt& e) {
    bad(path, fmt::format("the chunk table: {}", e.what()));
  }
  return chunks;
}

// The items of a point, decoding a chunk's records into `out`.
class PointDecoder {
 public:
  explicit PointDecoder(const LazItems& l) : rgb_at_(l.rgb_at()), extra_at_(l.extra_at()) {
    if (l.gps_time) gps_.emplace();
    if (l.rgb) rgb_.emplace();
    if (l.extra > 0) extra_.emplace(l.extra);
  }
  void decode(const unsigned char* begin, const unsigned char* end, std::uint64_t points,
              std::size_t record, unsigned char* out) {
    if (points == 0) return;
    if (static_cast<std::size_t>(end - begin) < record)
      throw LazCorrupt("the chunk is shorter than its first point");
    std::copy(begin, begin + record, out);
    point_.start(out);
    if (gps_) gps_->start(out + 20);
    if (rgb_) rgb_->start(out + rgb_at_);
    if (extra_) extra_->start(out + extra_at_);
    ArithmeticDecoder d(begin + record, end);
    for (std::uint64_t i = 1; i < points; ++i) {
      unsigned char* rec = out + i * record;
      point_.read(d, rec);
      if (gps_) gps_->read(d, rec + 20);
      if (rgb_) rgb_->read(d, rec + rgb_at_);
      if (extra_) extra_->read(d, rec + extra_at_);
    }
    // LASzip's own check: the points of a sound chunk use its bytes exactly.
    if (d.position() != end)
      throw LazCorrupt(fmt::format("its {} points decode from {} of its {} bytes (corrupt)", points,
                                   d.position() - begin, end - begin));
  }

 private:
  std::size_t rgb_at_, extra_at_;
  Point10Decoder point_;
  std::optional<GpsTimeDecoder> gps_;
  std::optional<RgbDecoder> rgb_;
  std::optional<ByteDecoder> extra_;
};

// A layered chunk (point formats 6 to 8): the first point raw, the number of points, each
// item's layer sizes, then the layers, each decoded on its own into `out`.
void decode_layered(const LazItems& l, const unsigned char* begin, const unsigned char* end,
                    std::uint64_t points, std::size_t record, unsigned char* out) {
  if (points == 0) return;
  if (static_cast<std::size_t>(end - begin) < record)
    throw LazCorrupt("the chunk is shorter than its first point");
  std::copy(begin, begin + record, out);
  const unsigned char* at = begin + record;
  const auto next_u32 = [&] {
    if (end - at < 4) throw LazCorrupt("the chunk ends inside its table of layers");
    const auto v = static_cast<std::uint32_t>(uint_at(at, 4));
    at += 4;
    return v;
  };
  const std::uint32_t count = next_u32();
  if (count != points)
    throw LazCorrupt(fmt::format("it holds {} points; the chunk table says {}", count, points));
  const std::size_t colour_layers = l.rgb ? (l.nir ? 2 : 1) : 0;
  std::vector<std::uint32_t> sizes(kPoint14Layers + colour_layers + l.extra);
  for (std::uint32_t& s : sizes) s = next_u32();
  std::vector<std::optional<ArithmeticDecoder>> layers(sizes.size());
  std::vector<ArithmeticDecoder*> decoders(sizes.size(), nullptr);
  std::vector<const unsigned char*> ends(sizes.size());
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    if (sizes[i] > static_cast<std::size_t>(end - at))
      throw LazCorrupt(
          fmt::format("layer {} of {} bytes runs past the chunk's end", i + 1, sizes[i]));
    ends[i] = at + sizes[i];
    if (sizes[i] > 0) decoders[i] = &layers[i].emplace(at, ends[i]);
    at = ends[i];
  }
  if (at != end)
    throw LazCorrupt(fmt::format("its layers end {} bytes before the chunk does", end - at));
  if (decoders[kXY] == nullptr && points > 1) throw LazCorrupt("its x and y layer is empty");
  Point14Decoder point;
  std::array<ArithmeticDecoder*, kPoint14Layers> own{};
  std::copy(decoders.begin(), decoders.begin() + kPoint14Layers, own.begin());
  point.start(out, own);
  const unsigned first_channel = (out[15] >> 4) & 3;
  std::optional<Colour14Decoder> colour;
  std::optional<Byte14Decoder> extra;
  if (l.rgb)
    colour.emplace(l.nir).start(out + l.rgb_at(), first_channel, decoders[kPoint14Layers],
                                l.nir ? decoders[kPoint14Layers + 1] : nullptr);
  if (l.extra > 0)
    extra.emplace(l.extra).start(
        out + l.extra_at(), first_channel,
        std::vector<ArithmeticDecoder*>(
            decoders.begin() + static_cast<std::ptrdiff_t>(kPoint14Layers + colour_layers),
            decoders.end()));
  for (std::uint64_t i = 1; i < points; ++i) {
    unsigned char* rec = out + i * record;
    const unsigned channel = point.read(rec);
    if (colour) colour->read(rec + l.rgb_at(), channel);
    if (extra) extra->read(rec + l.extra_at(), channel);
  }
  // As for pointwise chunks: the points of a sound layer use its bytes exactly.
  for (std::size_t i = 0; i < sizes.size(); ++i)
    if (decoders[i] != nullptr && decoders[i]->position() != ends[i])
      throw LazCorrupt(fmt::format("layer {} decodes from {} of its {} bytes (corrupt)", i + 1,
                                   decoders[i]->position() - (ends[i] - sizes[i]), sizes[i]));
}

}  // namespace

void read_laz(MappedFile& file, const LasHeader& h, Sink& sink) {
  const std::string& path = file.path();
  const std::string_view bytes = file.bytes();
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  const LazItems l = laszip_items(bytes, h, path);
  if (h.count == 0) return;
  const std::vector<Chunk> chunks = chunk_table(bytes, h, l, path);
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t batch = static_cast<std::size_t>(threads) * kChunksPerThread;
  std::vector<std::vector<unsigned char>> records(std::min(batch, chunks.size()));
  std::uint64_t n = 0;
  for (std::size_t first = 0; first < chunks.size(); first += batch) {
    const std::size_t size = std::min(batch, chunks.size() - first);
    std::vector<std::string> errors(size);
    parallel_for(threads, size, [&](std::size_t k) {
      const Chunk& c = chunks[first + k];
      records[k].resize(static_cast<std::size_t>(c.points) * h.record);
      try {
        if (l.point14)
          decode_layered(l, b + c.begin, b + c.end, c.points, h.record, records[k].data());
        else
          PointDecoder(l).decode(b + c.begin, b + c.end, c.points, h.record, records[k].data());
      } catch (const LazCorrupt& e) {
        errors[k] = e.what();
      }
    });
    for (std::size_t k = 0; k < size; ++k) {
      if (!errors[k].empty()) fail(fmt::format("{}: chunk {}: {}", path, first + k + 1, errors[k]));
      const Chunk& c = chunks[first + k];
      if (n == 0) start_points(h, records[k].data(), sink);
      for (std::uint64_t i = 0; i < c.points; ++i, ++n)
        add_record(h, records[k].data() + i * h.record, n, path, sink);
      file.passed(static_cast<std::size_t>(c.end));
    }
  }
  finish_points(sink);
}

}  // namespace lsys::core::io
