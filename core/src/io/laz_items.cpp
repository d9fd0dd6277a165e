// LASzip's version 2 item decoders (see laz_items.hpp).
#include "laz_items.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace lsys::core::io {
namespace {

// The contexts of a point's return: by the number of returns n (rows) and the return number
// r (columns) of LAS 1.0-1.3, a context for x and y (`map`) and one for z (`level`). The
// tables cover the numberings writers get wrong (r or n from 0, r > n) with contexts of
// their own.
constexpr unsigned char kReturnMap[8][8] = {
    {15, 14, 13, 12, 11, 10, 9, 8},  {14, 0, 1, 3, 6, 10, 10, 9},
    {13, 1, 2, 4, 7, 11, 11, 10},    {12, 3, 4, 5, 8, 12, 12, 11},
    {11, 6, 7, 8, 9, 13, 13, 12},    {10, 10, 11, 12, 13, 14, 14, 13},
    {9, 10, 11, 12, 13, 14, 15, 14}, {8, 9, 10, 11, 12, 13, 14, 15}};
constexpr unsigned char kReturnLevel[8][8] = {{0, 1, 2, 3, 4, 5, 6, 7}, {1, 0, 1, 2, 3, 4, 5, 6},
                                              {2, 1, 0, 1, 2, 3, 4, 5}, {3, 2, 1, 0, 1, 2, 3, 4},
                                              {4, 3, 2, 1, 0, 1, 2, 3}, {5, 4, 3, 2, 1, 0, 1, 2},
                                              {6, 5, 4, 3, 2, 1, 0, 1}, {7, 6, 5, 4, 3, 2, 1, 0}};

std::int32_t int32_at(const unsigned char* b) {
  std::uint32_t v;
  std::memcpy(&v, b, 4);
  return static_cast<std::int32_t>(v);
}
void put_int32(unsigned char* b, std::int32_t v) {
  std::memcpy(b, &v, 4);
}
std::uint16_t uint16_at(const unsigned char* b) {
  return static_cast<std::uint16_t>(b[0] | b[1] << 8);
}
void put_uint16(unsigned char* b, std::uint32_t v) {
  b[0] = static_cast<unsigned char>(v);
  b[1] = static_cast<unsigned char>(v >> 8);
}

std::int32_t wrap_add(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) + static_cast<std::uint32_t>(b));
}
std::int32_t wrap_mul(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) * static_cast<std::uint32_t>(b));
}

// A k's context: its even part, at most `cap`.
std::uint32_t k_context(std::uint32_t k, std::uint32_t cap) {
  return k < cap ? k & ~1u : cap;
}

std::uint32_t clamp_byte(std::int32_t v) {
  return static_cast<std::uint32_t>(std::clamp(v, 0, 255));
}

// GPS time codes: multiples of the last difference from -10 to 500; then (version 2) unchanged,
// a full time, and the switch to one of the other three sequences (GpsTimeState).
constexpr std::int32_t kMulti = 500, kMultiMinus = -10;
constexpr std::uint32_t kMultiples = kMulti - kMultiMinus + 1;
// A sequence's difference is replaced after 3 extreme multiples in a row.
constexpr std::int32_t kExtremes = 3;

}  // namespace

void Median5::add(std::int32_t x) {
  if (high) {
    if (x < v[2]) {
      v[4] = v[3], v[3] = v[2];
      if (x < v[0])
        v[2] = v[1], v[1] = v[0], v[0] = x;
      else if (x < v[1])
        v[2] = v[1], v[1] = x;
      else
        v[2] = x;
    } else {
      if (x < v[3])
        v[4] = v[3], v[3] = x;
      else
        v[4] = x;
      high = false;
    }
  } else {
    if (v[2] < x) {
      v[0] = v[1], v[1] = v[2];
      if (v[4] < x)
        v[2] = v[3], v[3] = v[4], v[4] = x;
      else if (v[3] < x)
        v[2] = v[3], v[3] = x;
      else
        v[2] = x;
    } else {
      if (v[1] < x)
        v[0] = v[1], v[1] = x;
      else
        v[0] = x;
      high = true;
    }
  }
}

Point10State::Point10State() : bit_byte_(256), classification_(256), user_data_(256) {}

SymbolModel& Point10State::model(std::vector<std::optional<SymbolModel>>& bank, unsigned char key) {
  if (!bank[key]) bank[key].emplace(256);
  return *bank[key];
}

void Point10State::start(const unsigned char* raw) {
  for (Median5& m : x_median_) m = Median5{};
  for (Median5& m : y_median_) m = Median5{};
  last_intensity_.fill(0);
  last_height_.fill(0);
  changed_.reset();
  intensity_.reset();
  for (SymbolModel& m : scan_angle_) m.reset();
  source_.reset();
  for (auto* bank : {&bit_byte_, &classification_, &user_data_})
    for (auto& m : *bank)
      if (m) m->reset();
  dx_.reset();
  dy_.reset();
  z_.reset();
  std::memcpy(last_.data(), raw, 20);
  last_[12] = last_[13] = 0;  // the intensity is predicted from 0, not from the raw point
}

void Point10Decoder::read(ArithmeticDecoder& d, unsigned char* out) {
  unsigned char* p = last_.data();
  const std::uint32_t changed = d.decode_symbol(changed_);
  if (changed & 32) p[14] = static_cast<unsigned char>(d.decode_symbol(model(bit_byte_, p[14])));
  const unsigned r = p[14] & 7u, n = (p[14] >> 3) & 7u;
  const unsigned m = kReturnMap[n][r], l = kReturnLevel[n][r];
  if (changed & 16) {
    const std::int32_t v = intensity_.decompress(d, last_intensity_[m], std::min(m, 3u));
    put_uint16(p + 12, static_cast<std::uint32_t>(v));
    last_intensity_[m] = uint16_at(p + 12);
  } else {
    put_uint16(p + 12, static_cast<std::uint32_t>(last_intensity_[m]));
  }
  if (changed & 8)
    p[15] = static_cast<unsigned char>(d.decode_symbol(model(classification_, p[15])));
  if (changed & 4) {
    const std::uint32_t v = d.decode_symbol(scan_angle_[(p[14] >> 6) & 1u]);
    p[16] = static_cast<unsigned char>(v + p[16]);
  }
  if (changed & 2) p[17] = static_cast<unsigned char>(d.decode_symbol(model(user_data_, p[17])));
  if (changed & 1) {
    const std::int32_t v = source_.decompress(d, uint16_at(p + 18), 0);
    put_uint16(p + 18, static_cast<std::uint32_t>(v));
  }
  const std::uint32_t single = n == 1;
  std::int32_t diff = dx_.decompress(d, x_median_[m].get(), single);
  put_int32(p, wrap_add(int32_at(p), diff));
  x_median_[m].add(diff);
  diff = dy_.decompress(d, y_median_[m].get(), single + k_context(dx_.k(), 20));
  put_int32(p + 4, wrap_add(int32_at(p + 4), diff));
  y_median_[m].add(diff);
  const std::uint32_t k = (dx_.k() + dy_.k()) / 2;
  const std::int32_t z = z_.decompress(d, last_height_[l], single + k_context(k, 18));
  put_int32(p + 8, z);
  last_height_[l] = z;
  std::memcpy(out, p, 20);
}

void Point10Encoder::write(ArithmeticEncoder& e, const unsigned char* rec) {
  unsigned char* p = last_.data();
  e.encode_symbol(changed_, 63);
  e.encode_symbol(model(bit_byte_, p[14]), rec[14]);
  p[14] = rec[14];
  const unsigned r = p[14] & 7u, n = (p[14] >> 3) & 7u;
  const unsigned m = kReturnMap[n][r], l = kReturnLevel[n][r];
  intensity_.compress(e, last_intensity_[m], uint16_at(rec + 12), std::min(m, 3u));
  last_intensity_[m] = uint16_at(rec + 12);
  e.encode_symbol(model(classification_, p[15]), rec[15]);
  e.encode_symbol(scan_angle_[(p[14] >> 6) & 1u], static_cast<unsigned char>(rec[16] - p[16]));
  e.encode_symbol(model(user_data_, p[17]), rec[17]);
  source_.compress(e, uint16_at(p + 18), uint16_at(rec + 18), 0);
  const std::uint32_t single = n == 1;
  std::int32_t diff = wrap_add(int32_at(rec), -int32_at(p));
  dx_.compress(e, x_median_[m].get(), diff, single);
  x_median_[m].add(diff);
  diff = wrap_add(int32_at(rec + 4), -int32_at(p + 4));
  dy_.compress(e, y_median_[m].get(), diff, single + k_context(dx_.k(), 20));
  y_median_[m].add(diff);
  const std::uint32_t k = (dx_.k() + dy_.k()) / 2;
  z_.compress(e, last_height_[l], int32_at(rec + 8), single + k_context(k, 18));
  last_height_[l] = int32_at(rec + 8);
  std::memcpy(p, rec, 20);
}

void GpsTimeState::start(const unsigned char* raw) {
  last_ = next_ = 0;
  diff_.fill(0);
  extreme_.fill(0);
  multi_.reset();
  zero_diff_.reset();
  time_.reset();
  std::memcpy(&time_bits_[0], raw, 8);
  time_bits_[1] = time_bits_[2] = time_bits_[3] = 0;
}

void GpsTimeDecoder::full(ArithmeticDecoder& d) {
  next_ = (next_ + 1) & 3;
  const auto high = static_cast<std::int32_t>(time_bits_[last_] >> 32);
  time_bits_[next_] =
      static_cast<std::uint64_t>(static_cast<std::uint32_t>(time_.decompress(d, high, 8))) << 32 |
      d.read_int();
  last_ = next_;
  diff_[last_] = 0;
  extreme_[last_] = 0;
}

void GpsTimeDecoder::read(ArithmeticDecoder& d, unsigned char* out) {
  const auto add = [&](std::int32_t diff) {
    time_bits_[last_] += static_cast<std::uint64_t>(static_cast<std::int64_t>(diff));
  };
  // An extreme multiple: counted, and the fourth in a row becomes the sequence's difference.
  const auto extreme = [&](std::int32_t diff) {
    if (++extreme_[last_] > kExtremes) diff_[last_] = diff, extreme_[last_] = 0;
  };
  for (;;) {
    if (diff_[last_] == 0) {
      const std::uint32_t multi = d.decode_symbol(zero_diff_);
      if (multi == zero_offset_) {
        diff_[last_] = time_.decompress(d, 0, 0);
        add(diff_[last_]);
        extreme_[last_] = 0;
      } else if (multi == zero_offset_ + 1) {
        full(d);
      } else if (multi > zero_offset_ + 1) {
        last_ = (last_ + multi - zero_offset_ - 1) & 3;
        continue;
      }
      break;
    }
    const std::uint32_t multi = d.decode_symbol(multi_);
    if (multi == 1) {
      add(time_.decompress(d, diff_[last_], 1));
      extreme_[last_] = 0;
    } else if (multi < kMultiples) {
      std::int32_t diff;
      const auto k = static_cast<std::int32_t>(multi);
      if (multi == 0) {
        diff = time_.decompress(d, 0, 7);
        extreme(diff);
      } else if (k < kMulti) {
        diff = time_.decompress(d, wrap_mul(k, diff_[last_]), k < 10 ? 2 : 3);
      } else if (k == kMulti) {
        diff = time_.decompress(d, wrap_mul(kMulti, diff_[last_]), 4);
        extreme(diff);
      } else if (kMulti - k > kMultiMinus) {
        diff = time_.decompress(d, wrap_mul(kMulti - k, diff_[last_]), 5);
      } else {
        diff = time_.decompress(d, wrap_mul(kMultiMinus, diff_[last_]), 6);
        extreme(diff);
      }
      add(diff);
    } else if (multi == full_code_) {
      full(d);
    } else if (multi > full_code_) {
      last_ = (last_ + multi - full_code_) & 3;
      continue;
    }
    break;
  }
  std::memcpy(out, &time_bits_[last_], 8);
}

void GpsTimeEncoder::write(ArithmeticEncoder& e, const unsigned char* rec) {
  std::uint64_t t;
  std::memcpy(&t, rec, 8);
  const auto diff = static_cast<std::int64_t>(t - time_bits_[last_]);
  if (diff >= INT32_MIN && diff <= INT32_MAX) {
    const auto d = static_cast<std::int32_t>(diff);
    if (diff_[last_] == 0) {
      e.encode_symbol(zero_diff_, zero_offset_);
      time_.compress(e, 0, d, 0);
      diff_[last_] = d;
    } else {
      e.encode_symbol(multi_, 1);
      time_.compress(e, diff_[last_], d, 1);
    }
    time_bits_[last_] = t;
    extreme_[last_] = 0;
    return;
  }
  e.encode_symbol(diff_[last_] == 0 ? zero_diff_ : multi_,
                  diff_[last_] == 0 ? zero_offset_ + 1 : full_code_);
  next_ = (next_ + 1) & 3;
  time_.compress(e, static_cast<std::int32_t>(time_bits_[last_] >> 32),
                 static_cast<std::int32_t>(t >> 32), 8);
  e.write_int(static_cast<std::uint32_t>(t));
  last_ = next_;
  time_bits_[last_] = t;
  diff_[last_] = 0;
  extreme_[last_] = 0;
}

void RgbState::start(const unsigned char* raw) {
  used_.reset();
  for (SymbolModel& m : diff_) m.reset();
  for (int c = 0; c < 3; ++c) last_[c] = uint16_at(raw + 2 * c);
}

void RgbState::last(unsigned char* out) const {
  for (int c = 0; c < 3; ++c) put_uint16(out + 2 * c, last_[c]);
}

void RgbDecoder::read(ArithmeticDecoder& d, unsigned char* out) {
  const std::uint32_t used = d.decode_symbol(used_);
  std::array<std::uint32_t, 3> rgb{};
  const auto low = [](std::uint32_t v) { return static_cast<std::int32_t>(v & 0xFF); };
  const auto high = [](std::uint32_t v) { return static_cast<std::int32_t>(v >> 8); };
  // A byte: its correction (when `bit` of `used` is set) to a prediction, modulo 256.
  const auto byte = [&](int bit, std::uint32_t prediction, std::uint32_t keep) {
    return (used & (1u << bit))
               ? (d.decode_symbol(diff_[static_cast<std::size_t>(bit)]) + prediction) & 0xFF
               : keep;
  };
  rgb[0] = byte(0, low(last_[0]), low(last_[0]));
  rgb[0] |= byte(1, high(last_[0]), high(last_[0])) << 8;
  if (used & (1u << 6)) {
    std::int32_t diff = low(rgb[0]) - low(last_[0]);
    rgb[1] = byte(2, clamp_byte(diff + low(last_[1])), low(last_[1]));
    if (used & (1u << 4)) diff = (diff + low(rgb[1]) - low(last_[1])) / 2;
    rgb[2] = byte(4, clamp_byte(diff + low(last_[2])), low(last_[2]));
    diff = high(rgb[0]) - high(last_[0]);
    rgb[1] |= byte(3, clamp_byte(diff + high(last_[1])), high(last_[1])) << 8;
    if (used & (1u << 5)) diff = (diff + high(rgb[1]) - high(last_[1])) / 2;
    rgb[2] |= byte(5, clamp_byte(diff + high(last_[2])), high(last_[2])) << 8;
  } else {
    rgb[1] = rgb[2] = rgb[0];
  }
  for (int c = 0; c < 3; ++c) {
    last_[c] = static_cast<std::uint16_t>(rgb[c]);
    put_uint16(out + 2 * c, rgb[c]);
  }
}

void RgbEncoder::write(ArithmeticEncoder& e, const unsigned char* rec) {
  std::array<std::int32_t, 3> lo{}, hi{}, last_lo{}, last_hi{};
  for (int c = 0; c < 3; ++c) {
    const std::uint16_t v = uint16_at(rec + 2 * c);
    lo[c] = v & 0xFF, hi[c] = v >> 8, last_lo[c] = last_[c] & 0xFF, last_hi[c] = last_[c] >> 8;
    last_[c] = v;
  }
  e.encode_symbol(used_, 0x7F);
  // Byte `bit` as its correction to a prediction, modulo 256.
  const auto byte = [&](int bit, std::int32_t value, std::int32_t prediction) {
    e.encode_symbol(diff_[static_cast<std::size_t>(bit)],
                    static_cast<std::uint32_t>(value - prediction) & 0xFF);
  };
  byte(0, lo[0], last_lo[0]);
  byte(1, hi[0], last_hi[0]);
  std::int32_t diff = lo[0] - last_lo[0];
  byte(2, lo[1], static_cast<std::int32_t>(clamp_byte(diff + last_lo[1])));
  diff = (diff + lo[1] - last_lo[1]) / 2;
  byte(4, lo[2], static_cast<std::int32_t>(clamp_byte(diff + last_lo[2])));
  diff = hi[0] - last_hi[0];
  byte(3, hi[1], static_cast<std::int32_t>(clamp_byte(diff + last_hi[1])));
  diff = (diff + hi[1] - last_hi[1]) / 2;
  byte(5, hi[2], static_cast<std::int32_t>(clamp_byte(diff + last_hi[2])));
}

void ByteState::start(const unsigned char* raw) {
  for (SymbolModel& m : models_) m.reset();
  std::memcpy(last_.data(), raw, last_.size());
}

void ByteDecoder::read(ArithmeticDecoder& d, unsigned char* out) {
  for (std::size_t i = 0; i < last_.size(); ++i)
    out[i] = last_[i] = static_cast<unsigned char>(last_[i] + d.decode_symbol(models_[i]));
}

void ByteEncoder::write(ArithmeticEncoder& e, const unsigned char* rec) {
  for (std::size_t i = 0; i < last_.size(); ++i) {
    e.encode_symbol(models_[i], static_cast<unsigned char>(rec[i] - last_[i]));
    last_[i] = rec[i];
  }
}

}  // namespace lsys::core::io
