// LASzip's item decoders (version 2) for LAS point formats 0 to 3: the 20-byte core of every
// point (POINT10), its GPS time (GPSTIME11), its colour (RGB12) and extra bytes (BYTE), each
// predicting a point from the points before it in its chunk. A chunk's first point is stored
// raw; the decoders start from it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "laz_codec.hpp"

namespace lsys::core::io {

// The median of the last five values, kept as LASzip keeps it (the middle of five sorted
// slots, each new value replacing one end in turn).
struct Median5 {
  std::array<std::int32_t, 5> v{};
  bool high = true;
  void add(std::int32_t x);
  std::int32_t get() const { return v[2]; }
};

// The x, y, z integers, intensity and the rest of a point's first 20 bytes: what their
// decoder and encoder keep of the points before.
class Point10State {
 public:
  Point10State();
  void start(const unsigned char* raw);

 protected:
  SymbolModel& model(std::vector<std::optional<SymbolModel>>& bank, unsigned char key);

  std::array<unsigned char, 20> last_{};
  SymbolModel changed_{64};
  IntegerCoder intensity_{16, 4}, source_{16, 1};
  IntegerCoder dx_{32, 2}, dy_{32, 22}, z_{32, 20};
  std::array<SymbolModel, 2> scan_angle_{SymbolModel(256), SymbolModel(256)};
  // Created at a context's first use, reset with the chunk.
  std::vector<std::optional<SymbolModel>> bit_byte_, classification_, user_data_;
  std::array<Median5, 16> x_median_, y_median_;
  std::array<std::int32_t, 16> last_intensity_{};
  std::array<std::int32_t, 8> last_height_{};
};

class Point10Decoder : public Point10State {
 public:
  void read(ArithmeticDecoder& d, unsigned char* out);
};

// Codes every field as changed (the models make the unchanged ones cost next to nothing).
class Point10Encoder : public Point10State {
 public:
  void write(ArithmeticEncoder& e, const unsigned char* rec);
};

// The GPS time coder of GPSTIME11 (version 2) and of POINT14 (version 3, whose times change
// only where the point says so: no code for an unchanged time).
class GpsTimeState {
 public:
  explicit GpsTimeState(unsigned version = 2)
      : zero_offset_(version == 2 ? 1 : 0),
        full_code_(version == 2 ? 512 : 511),
        multi_(version == 2 ? 516 : 515),
        zero_diff_(version == 2 ? 6 : 5) {}
  void start(const unsigned char* raw);

 protected:
  // After a zero difference: the code of a 32-bit difference (a full time and the sequence
  // switches follow it); after another: the code of a full time (the switches follow it).
  std::uint32_t zero_offset_, full_code_;
  SymbolModel multi_, zero_diff_;
  IntegerCoder time_{32, 9};
  // Four interleaved sequences of times, each with its last difference.
  std::uint32_t last_ = 0, next_ = 0;
  std::array<std::uint64_t, 4> time_bits_{};
  std::array<std::int32_t, 4> diff_{}, extreme_{};
};

class GpsTimeDecoder : public GpsTimeState {
 public:
  using GpsTimeState::GpsTimeState;
  void read(ArithmeticDecoder& d, unsigned char* out);

 private:
  void full(ArithmeticDecoder& d);
};

// Codes each time as a difference from the last of its sequence when it fits 32 bits, else
// whole (in a new sequence); never the decoder's multiples or sequence switches.
class GpsTimeEncoder : public GpsTimeState {
 public:
  using GpsTimeState::GpsTimeState;
  void write(ArithmeticEncoder& e, const unsigned char* rec);
};

class RgbState {
 public:
  void start(const unsigned char* raw);
  // The last colour, as its record holds it; and the colour predictions start from.
  void last(unsigned char* out) const;
  const std::array<std::uint16_t, 3>& colour() const { return last_; }
  void set_colour(const std::array<std::uint16_t, 3>& c) { last_ = c; }

 protected:
  SymbolModel used_{128};
  std::array<SymbolModel, 6> diff_{SymbolModel(256), SymbolModel(256), SymbolModel(256),
                                   SymbolModel(256), SymbolModel(256), SymbolModel(256)};
  std::array<std::uint16_t, 3> last_{};
};

class RgbDecoder : public RgbState {
 public:
  void read(ArithmeticDecoder& d, unsigned char* out);
};

// Codes all six bytes as corrections.
class RgbEncoder : public RgbState {
 public:
  void write(ArithmeticEncoder& e, const unsigned char* rec);
};

class ByteState {
 public:
  explicit ByteState(std::size_t bytes) : models_(bytes, SymbolModel(256)), last_(bytes) {}
  void start(const unsigned char* raw);

 protected:
  std::vector<SymbolModel> models_;
  std::vector<unsigned char> last_;
};

class ByteDecoder : public ByteState {
 public:
  using ByteState::ByteState;
  void read(ArithmeticDecoder& d, unsigned char* out);
};

class ByteEncoder : public ByteState {
 public:
  using ByteState::ByteState;
  void write(ArithmeticEncoder& e, const unsigned char* rec);
};

}  // namespace lsys::core::io
