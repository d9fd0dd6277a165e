// LASzip's arithmetic decoder, models and integer decompressor (see laz_codec.hpp).
#include "laz_codec.hpp"

#include <algorithm>
#include <cstdint>

namespace lsys::core::io {
namespace {

// The coder's interval: renormalized below 2^24, at most 2^32 - 1.
constexpr std::uint32_t kMinLength = 0x01000000u;
constexpr std::uint32_t kMaxLength = 0xFFFFFFFFu;
// Bit models: probabilities of 13 bits, counts halved past 2^13.
constexpr std::uint32_t kBitLengthShift = 13;
constexpr std::uint32_t kBitMaxCount = 1u << kBitLengthShift;
// Symbol models: distributions of 15 bits, counts halved past 2^15.
constexpr std::uint32_t kLengthShift = 15;
constexpr std::uint32_t kMaxCount = 1u << kLengthShift;
// Models adapt every few symbols, the interval growing by 5/4 to at most 64 bits or 8 times
// the alphabet (plus 6).
constexpr std::uint32_t kMaxBitCycle = 64;
// A decoder past its chunk reads zeros, as many as an encoder's flush can leave it short;
// beyond that the stream is not one.
constexpr int kMaxOverrun = 4;

}  // namespace

void BitModel::reset() {
  bit_0_count_ = 1;
  bit_count_ = 2;
  bit_0_prob_ = 1u << (kBitLengthShift - 1);
  bits_until_update_ = update_cycle_ = 4;
}

void BitModel::update() {
  if ((bit_count_ += update_cycle_) > kBitMaxCount) {
    bit_count_ = (bit_count_ + 1) >> 1;
    bit_0_count_ = (bit_0_count_ + 1) >> 1;
    if (bit_0_count_ == bit_count_) ++bit_count_;
  }
  const std::uint32_t scale = 0x80000000u / bit_count_;
  bit_0_prob_ = (bit_0_count_ * scale) >> (31 - kBitLengthShift);
  update_cycle_ = std::min((5 * update_cycle_) >> 2, kMaxBitCycle);
  bits_until_update_ = update_cycle_;
}

SymbolModel::SymbolModel(std::uint32_t symbols)
    : symbols_(symbols), last_symbol_(symbols - 1), distribution_(symbols), symbol_count_(symbols) {
  if (symbols_ > 16) {
    std::uint32_t table_bits = 3;
    while (symbols_ > (1u << (table_bits + 2))) ++table_bits;
    table_size_ = 1u << table_bits;
    table_shift_ = kLengthShift - table_bits;
    decoder_table_.resize(table_size_ + 2);
  }
  reset();
}

void SymbolModel::reset() {
  total_count_ = 0;
  update_cycle_ = symbols_;
  std::fill(symbol_count_.begin(), symbol_count_.end(), 1u);
  update();
  symbols_until_update_ = update_cycle_ = (symbols_ + 6) >> 1;
}

void SymbolModel::update() {
  if ((total_count_ += update_cycle_) > kMaxCount) {
    total_count_ = 0;
    for (std::uint32_t& c : symbol_count_) total_count_ += (c = (c + 1) >> 1);
  }
  const std::uint32_t scale = 0x80000000u / total_count_;
  std::uint32_t sum = 0, s = 0;
  for (std::uint32_t k = 0; k < symbols_; ++k) {
    distribution_[k] = (scale * sum) >> (31 - kLengthShift);
    sum += symbol_count_[k];
    if (table_size_ == 0) continue;
    const std::uint32_t w = distribution_[k] >> table_shift_;
    while (s < w) decoder_table_[++s] = k - 1;
  }
  if (table_size_ > 0) {
    decoder_table_[0] = 0;
    while (s <= table_size_) decoder_table_[++s] = symbols_ - 1;
  }
  update_cycle_ = std::min((5 * update_cycle_) >> 2, (symbols_ + 6) << 3);
  symbols_until_update_ = update_cycle_;
}

ArithmeticDecoder::ArithmeticDecoder(const unsigned char* begin, const unsigned char* end)
    : at_(begin), end_(end), length_(kMaxLength) {
  for (int i = 0; i < 4; ++i) value_ = value_ << 8 | next_byte();
}

unsigned char ArithmeticDecoder::next_byte() {
  if (at_ < end_) return *at_++;
  if (at_ - end_ >= kMaxOverrun) throw LazCorrupt("the compressed points run past the chunk's end");
  ++at_;
  return 0;
}

void ArithmeticDecoder::renormalize() {
  do value_ = value_ << 8 | next_byte();
  while ((length_ <<= 8) < kMinLength);
}

std::uint32_t ArithmeticDecoder::decode_bit(BitModel& m) {
  const std::uint32_t x = m.bit_0_prob_ * (length_ >> kBitLengthShift);
  const std::uint32_t bit = value_ >= x;
  if (bit == 0) {
    length_ = x;
    ++m.bit_0_count_;
  } else {
    value_ -= x;
    length_ -= x;
  }
  if (length_ < kMinLength) renormalize();
  if (--m.bits_until_update_ == 0) m.update();
  return bit;
}

std::uint32_t ArithmeticDecoder::decode_symbol(SymbolModel& m) {
  if (value_ >= length_) throw LazCorrupt("the arithmetic-coded stream is broken");
  std::uint32_t sym = 0, x = 0, y = length_;
  if (m.table_size_ > 0) {
    const std::uint32_t dv = value_ / (length_ >>= kLengthShift);
    const std::uint32_t t = dv >> m.table_shift_;
    sym = m.decoder_table_[t];
    std::uint32_t n = m.decoder_table_[t + 1] + 1;
    while (n > sym + 1) {
      const std::uint32_t k = (sym + n) >> 1;
      if (m.distribution_[k] > dv)
        n = k;
      else
        sym = k;
    }
    x = m.distribution_[sym] * length_;
    if (sym != m.last_symbol_) y = m.distribution_[sym + 1] * length_;
  } else {
    length_ >>= kLengthShift;
    std::uint32_t n = m.symbols_, k = n >> 1;
    do {
      const std::uint32_t z = length_ * m.distribution_[k];
      if (z > value_) {
        n = k;
        y = z;
      } else {
        sym = k;
        x = z;
      }
    } while ((k = (sym + n) >> 1) != sym);
  }
  value_ -= x;
  length_ = y - x;
  if (length_ < kMinLength) renormalize();
  ++m.symbol_count_[sym];
  if (--m.symbols_until_update_ == 0) m.update();
  return sym;
}

std::uint32_t ArithmeticDecoder::read_bits(std::uint32_t bits) {
  if (bits > 19) {
    const std::uint32_t low = read_short();
    return read_bits(bits - 16) << 16 | low;
  }
  const std::uint32_t sym = value_ / (length_ >>= bits);
  value_ -= length_ * sym;
  if (length_ < kMinLength) renormalize();
  return sym;
}

std::uint32_t ArithmeticDecoder::read_short() {
  const std::uint32_t sym = value_ / (length_ >>= 16);
  value_ -= length_ * sym;
  if (length_ < kMinLength) renormalize();
  return sym;
}

std::uint32_t ArithmeticDecoder::read_int() {
  const std::uint32_t low = read_short();
  return read_short() << 16 | low;
}

IntegerCoder::IntegerCoder(std::uint32_t bits, std::uint32_t contexts, std::uint32_t bits_high)
    : bits_high_(bits_high) {
  if (bits > 0 && bits < 32) {
    corr_bits_ = bits;
    corr_range_ = 1u << bits;
    corr_min_ = -static_cast<std::int32_t>(corr_range_ / 2);
  } else {
    corr_bits_ = 32;
    corr_range_ = 0;
    corr_min_ = INT32_MIN;
  }
  lengths_.assign(contexts, SymbolModel(corr_bits_ + 1));
  for (std::uint32_t i = 1; i <= corr_bits_; ++i)
    correctors_.emplace_back(1u << std::min(i, bits_high_));
}

void IntegerCoder::reset() {
  k_ = 0;
  for (SymbolModel& m : lengths_) m.reset();
  zero_.reset();
  for (SymbolModel& m : correctors_) m.reset();
}

std::int32_t IntegerCoder::read_corrector(ArithmeticDecoder& d, SymbolModel& bits) {
  k_ = d.decode_symbol(bits);
  if (k_ == 0) return static_cast<std::int32_t>(d.decode_bit(zero_));
  if (k_ >= 32) return corr_min_;
  std::uint32_t c = d.decode_symbol(correctors_[k_ - 1]);
  if (k_ > bits_high_) {
    const std::uint32_t low_bits = k_ - bits_high_;
    c = c << low_bits | d.read_bits(low_bits);
  }
  // c in [0, 2^k): the corrections of length k are [-(2^k - 1), -2^(k-1)] and [2^(k-1), 2^k].
  if (c >= (1u << (k_ - 1)))
    c += 1;
  else
    c -= (1u << k_) - 1;
  return static_cast<std::int32_t>(c);
}

std::int32_t IntegerCoder::decompress(ArithmeticDecoder& d, std::int32_t prediction,
                                      std::uint32_t context) {
  const std::uint32_t c = static_cast<std::uint32_t>(read_corrector(d, lengths_[context]));
  auto real = static_cast<std::int32_t>(static_cast<std::uint32_t>(prediction) + c);
  if (corr_range_ != 0) {
    if (real < 0)
      real += static_cast<std::int32_t>(corr_range_);
    else if (static_cast<std::uint32_t>(real) >= corr_range_)
      real -= static_cast<std::int32_t>(corr_range_);
  }
  return real;
}

void ArithmeticEncoder::carry() {
  auto p = out_.end();
  while (*--p == 0xFF) *p = 0;
  ++*p;
}

void ArithmeticEncoder::renormalize() {
  do {
    out_.push_back(static_cast<unsigned char>(base_ >> 24));
    base_ <<= 8;
  } while ((length_ <<= 8) < kMinLength);
}

void ArithmeticEncoder::encode_bit(BitModel& m, std::uint32_t bit) {
  const std::uint32_t x = m.bit_0_prob_ * (length_ >> kBitLengthShift);
  if (bit == 0) {
    length_ = x;
    ++m.bit_0_count_;
  } else {
    const std::uint32_t before = base_;
    base_ += x;
    length_ -= x;
    if (before > base_) carry();
  }
  if (length_ < kMinLength) renormalize();
  if (--m.bits_until_update_ == 0) m.update();
}

void ArithmeticEncoder::encode_symbol(SymbolModel& m, std::uint32_t sym) {
  const std::uint32_t before = base_;
  if (sym == m.last_symbol_) {
    const std::uint32_t x = m.distribution_[sym] * (length_ >> kLengthShift);
    base_ += x;
    length_ -= x;
  } else {
    const std::uint32_t x = m.distribution_[sym] * (length_ >>= kLengthShift);
    base_ += x;
    length_ = m.distribution_[sym + 1] * length_ - x;
  }
  if (before > base_) carry();
  if (length_ < kMinLength) renormalize();
  ++m.symbol_count_[sym];
  if (--m.symbols_until_update_ == 0) m.update();
}

void ArithmeticEncoder::write_bits(std::uint32_t bits, std::uint32_t value) {
  if (bits > 19) {
    write_short(value & 0xFFFF);
    value >>= 16;
    bits -= 16;
  }
  const std::uint32_t before = base_;
  base_ += value * (length_ >>= bits);
  if (before > base_) carry();
  if (length_ < kMinLength) renormalize();
}

void ArithmeticEncoder::write_short(std::uint32_t value) {
  const std::uint32_t before = base_;
  base_ += value * (length_ >>= 16);
  if (before > base_) carry();
  if (length_ < kMinLength) renormalize();
}

void ArithmeticEncoder::write_int(std::uint32_t value) {
  write_short(value & 0xFFFF);
  write_short(value >> 16);
}

std::vector<unsigned char> ArithmeticEncoder::done() {
  const std::uint32_t before = base_;
  const bool another_byte = length_ > 2 * kMinLength;
  if (another_byte) {
    base_ += kMinLength;
    length_ = kMinLength >> 1;
  } else {
    base_ += kMinLength >> 1;
    length_ = kMinLength >> 9;
  }
  if (before > base_) carry();
  renormalize();
  out_.insert(out_.end(), another_byte ? 3 : 2, 0);
  return std::move(out_);
}

void IntegerCoder::compress(ArithmeticEncoder& e, std::int32_t prediction, std::int32_t real,
                            std::uint32_t context) {
  std::int64_t c = static_cast<std::int32_t>(static_cast<std::uint32_t>(real) -
                                             static_cast<std::uint32_t>(prediction));
  if (corr_range_ != 0) {
    if (c < corr_min_)
      c += corr_range_;
    else if (c > corr_min_ + static_cast<std::int64_t>(corr_range_) - 1)
      c -= corr_range_;
  }
  // The tightest [-(2^k - 1), 2^k] holding c.
  std::uint64_t magnitude =
      c <= 0 ? static_cast<std::uint64_t>(-c) : static_cast<std::uint64_t>(c - 1);
  std::uint32_t k = 0;
  while (magnitude) magnitude >>= 1, ++k;
  k_ = k;
  e.encode_symbol(lengths_[context], k);
  if (k == 0) {
    e.encode_bit(zero_, static_cast<std::uint32_t>(c));
    return;
  }
  if (k >= 32) return;
  auto v = static_cast<std::uint32_t>(c < 0 ? c + ((std::int64_t{1} << k) - 1) : c - 1);
  if (k <= bits_high_) {
    e.encode_symbol(correctors_[k - 1], v);
  } else {
    const std::uint32_t low_bits = k - bits_high_;
    e.encode_symbol(correctors_[k - 1], v >> low_bits);
    e.write_bits(low_bits, v & ((1u << low_bits) - 1));
  }
}

}  // namespace lsys::core::io
