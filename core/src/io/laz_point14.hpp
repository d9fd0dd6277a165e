// LASzip's POINT14 item (version 3) for LAS point formats 6 to 10: the 30-byte core of a point,
// coded in a layered chunk, nine layers each with its own arithmetic coder, so that a layer
// whose values never change in the chunk is left out. Each scanner channel is a context of
// its own, with its own models and last point; the point's channel tells the other items
// (laz_items14.hpp) which of theirs to use.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <vector>

#include "laz_codec.hpp"
#include "laz_items.hpp"

namespace lsys::core::io {

// The layers, in the order of the chunk.
enum Point14Layer : unsigned {
  kXY,
  kZ,
  kClassification,
  kFlags,
  kIntensity,
  kScanAngle,
  kUserData,
  kPointSource,
  kGpsTime,
  kPoint14Layers
};

// A format-6 record's fields.
struct Point14 {
  std::int32_t x = 0, y = 0, z = 0;
  std::uint16_t intensity = 0;
  std::uint8_t return_number = 0, returns = 0;
  std::uint8_t class_flags = 0, channel = 0, direction = 0, edge = 0;
  std::uint8_t classification = 0, user_data = 0;
  std::int16_t scan_angle = 0;
  std::uint16_t source = 0;
  std::uint64_t gps_bits = 0;

  static Point14 unpack(const unsigned char* rec);
  void pack(unsigned char* rec) const;
};

// What the decoder and encoder keep of a channel's points.
struct Point14Context {
  explicit Point14Context(const Point14& first);

  Point14 last;
  bool gps_changed = false;  // between the last point and the one before it
  std::array<SymbolModel, 8> changed;
  SymbolModel channel{3}, return_gps_same{13};
  std::array<std::optional<SymbolModel>, 16> returns, return_number;
  IntegerCoder dx{32, 2}, dy{32, 22}, z{32, 20}, intensity{16, 4}, scan_angle{16, 2}, source{16, 1};
  std::array<std::optional<SymbolModel>, 64> classification, flags, user_data;
  std::array<Median5, 12> x_median, y_median;
  std::array<std::int32_t, 8> last_z{};
  std::array<std::uint16_t, 8> last_intensity{};
};

// The chunk's channels: a context each, made when the chunk first uses it, from the point
// before (the first point for the first channel).
template <class Gps>
class Point14Channels {
 protected:
  void begin(const unsigned char* raw) {
    for (auto& c : contexts_) c.reset();
    const Point14 first = Point14::unpack(raw);
    current_ = first.channel;
    use(current_, first);
  }
  Point14Context& use(unsigned channel, const Point14& from) {
    if (!contexts_[channel]) {
      contexts_[channel] = std::make_unique<Point14Context>(from);
      unsigned char gps[8];
      std::memcpy(gps, &from.gps_bits, 8);
      gps_[channel].emplace(3);
      gps_[channel]->start(gps);
    }
    return *contexts_[channel];
  }

  std::array<std::unique_ptr<Point14Context>, 4> contexts_;
  std::array<std::optional<Gps>, 4> gps_;
  unsigned current_ = 0;
};

class Point14Decoder : public Point14Channels<GpsTimeDecoder> {
 public:
  // A chunk's first point (raw), and its layers' decoders (nullptr: unchanged in the chunk).
  void start(const unsigned char* raw,
             const std::array<ArithmeticDecoder*, kPoint14Layers>& layers);
  // Decodes the next point; returns the context LASzip hands the other items: the point's
  // scanner channel where it changed from the point before, else 0.
  unsigned read(unsigned char* out);

 private:
  std::array<ArithmeticDecoder*, kPoint14Layers> layers_{};
};

// The encoder the decoder mirrors, a chunk at a time.
class Point14Encoder : public Point14Channels<GpsTimeEncoder> {
 public:
  void start(const unsigned char* raw);
  // Codes the next point; returns the context as Point14Decoder::read does.
  unsigned write(const unsigned char* rec);
  // The chunk's layers: their bytes, empty for a layer no point changed.
  std::array<std::vector<unsigned char>, kPoint14Layers> done();

 private:
  std::array<std::optional<ArithmeticEncoder>, kPoint14Layers> layers_;
  std::array<bool, kPoint14Layers> changed_{};
};

}  // namespace lsys::core::io
