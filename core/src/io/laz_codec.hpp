// The entropy coding of LASzip's compressed points (the LASzip compression description,
// after Said's arithmetic coder): an arithmetic decoder over one chunk's bytes and its
// encoder, their adaptive bit and symbol models, and the integer coder that codes a value as
// a correction to a prediction (the correction's bit length k as a symbol, then its bits). Every
// operation is in 32-bit unsigned arithmetic, as the encoder's, so that a decoding is exact.
//
// A stream that is not one (the bytes of the chunk run out, or the decoder's state is one no
// encoder leaves) throws LazCorrupt; the reader names the chunk.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace lsys::core::io {

struct LazCorrupt : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// An adaptive binary model.
class BitModel {
 public:
  BitModel() { reset(); }
  void reset();

 private:
  friend class ArithmeticDecoder;
  friend class ArithmeticEncoder;
  void update();
  std::uint32_t update_cycle_ = 0, bits_until_update_ = 0;
  std::uint32_t bit_0_prob_ = 0, bit_0_count_ = 0, bit_count_ = 0;
};

// An adaptive model of `symbols` symbols (2 to 2048); above 16 symbols, a table speeds up the
// search for the interval a value falls in.
class SymbolModel {
 public:
  explicit SymbolModel(std::uint32_t symbols);
  void reset();

 private:
  friend class ArithmeticDecoder;
  friend class ArithmeticEncoder;
  void update();
  std::uint32_t symbols_, last_symbol_;
  std::uint32_t table_size_ = 0, table_shift_ = 0;
  std::uint32_t total_count_ = 0, update_cycle_ = 0, symbols_until_update_ = 0;
  std::vector<std::uint32_t> distribution_, symbol_count_, decoder_table_;
};

class ArithmeticDecoder {
 public:
  // Starts decoding at `begin` (reads its first 4 bytes); the stream must not go past `end`.
  ArithmeticDecoder(const unsigned char* begin, const unsigned char* end);

  std::uint32_t decode_bit(BitModel& m);
  std::uint32_t decode_symbol(SymbolModel& m);
  // `bits` (1 to 32) raw bits, a 16-bit value and a 32-bit one.
  std::uint32_t read_bits(std::uint32_t bits);
  std::uint32_t read_short();
  std::uint32_t read_int();
  // Where the next byte would be read from. After a chunk's last point, an encoder's stream
  // leaves it exactly at the chunk's end.
  const unsigned char* position() const { return at_; }

 private:
  unsigned char next_byte();
  void renormalize();
  const unsigned char *at_, *end_;
  std::uint32_t value_ = 0, length_ = 0;
};

// The encoder the decoder mirrors, into a growing buffer.
class ArithmeticEncoder {
 public:
  void encode_bit(BitModel& m, std::uint32_t bit);
  void encode_symbol(SymbolModel& m, std::uint32_t sym);
  void write_bits(std::uint32_t bits, std::uint32_t value);
  void write_short(std::uint32_t value);
  void write_int(std::uint32_t value);
  // Flushes the interval (and the bytes a decoder reads ahead) and returns the stream.
  std::vector<unsigned char> done();

 private:
  void carry();
  void renormalize();
  std::vector<unsigned char> out_;
  std::uint32_t base_ = 0, length_ = 0xFFFFFFFFu;
};

// Integers coded as corrections to a prediction, each of `contexts` contexts with its own
// model of the correction's bit length. `bits` is the values' width (32: any int32); lengths
// above `bits_high` code their top bits with a model and the rest raw.
class IntegerCoder {
 public:
  IntegerCoder(std::uint32_t bits, std::uint32_t contexts, std::uint32_t bits_high = 8);
  // Back to the models' initial state (a chunk starts afresh).
  void reset();
  std::int32_t decompress(ArithmeticDecoder& d, std::int32_t prediction, std::uint32_t context);
  void compress(ArithmeticEncoder& e, std::int32_t prediction, std::int32_t real,
                std::uint32_t context);
  // The bit length of the last correction decoded.
  std::uint32_t k() const { return k_; }

 private:
  std::int32_t read_corrector(ArithmeticDecoder& d, SymbolModel& bits);
  std::uint32_t bits_high_, corr_bits_, corr_range_;
  std::int32_t corr_min_;
  std::uint32_t k_ = 0;
  std::vector<SymbolModel> lengths_;
  BitModel zero_;                        // the correction of length 0: 0 or 1
  std::vector<SymbolModel> correctors_;  // lengths 1..corr_bits: [k - 1]
};

}  // namespace lsys::core::io
