// LASzip's version 3 items beside POINT14 (laz_point14.hpp) in a layered chunk: the colour of
// formats 7 and 8 (RGB14, one layer), their near infrared (RGBNIR14, a second layer) and extra
// bytes (BYTE14, a layer a byte). Each keeps a context per scanner channel, switched by the
// context POINT14 hands it (laz_items14.cpp says how LASzip uses it); a context first used in a
// chunk starts from the last value of the one before. A layer left out of a chunk keeps its
// values.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "laz_codec.hpp"
#include "laz_items.hpp"

namespace lsys::core::io {

// The near infrared's two bytes: which changed, and their corrections.
struct NirState {
  SymbolModel used{4};
  std::array<SymbolModel, 2> diff{SymbolModel(256), SymbolModel(256)};
  std::uint16_t last = 0;
};

// The colour's contexts, a channel each (RgbDecoder or RgbEncoder models and last colour).
template <class Rgb>
class Colour14Channels {
 public:
  explicit Colour14Channels(bool nir) : nir_(nir) {}

 protected:
  // The chunk's first colour (6 bytes, 8 with near infrared) and its channel.
  void begin(const unsigned char* raw, unsigned context) {
    for (auto& c : rgb_) c.reset();
    for (auto& c : nirs_) c.reset();
    current_ = context;
    rgb_[context].emplace().start(raw);
    if (nir_) nirs_[context].emplace().last = static_cast<std::uint16_t>(raw[6] | raw[7] << 8);
  }
  // Switches to `context`; returns the context whose last value the point predicts from:
  // LASzip's reading, which its writing mirrors, predicts from the last value of the context
  // current when the point began, with the models of the context POINT14 hands it. The two
  // differ on a point that switches to a context used before in the chunk. A context first
  // used starts from the last value before it and is the one predicted from.
  unsigned use(unsigned context) {
    unsigned owner = current_;
    if (context != current_) {
      if (!rgb_[context]) {
        unsigned char last[6];
        rgb_[current_]->last(last);
        rgb_[context].emplace().start(last);
        if (nir_) nirs_[context].emplace().last = nirs_[current_]->last;
        owner = context;
      }
      current_ = context;
    }
    return owner;
  }

  bool nir_;
  std::array<std::optional<Rgb>, 4> rgb_;
  std::array<std::optional<NirState>, 4> nirs_;
  unsigned current_ = 0;
};

class Colour14Decoder : public Colour14Channels<RgbDecoder> {
 public:
  using Colour14Channels::Colour14Channels;
  // The chunk's first colour, its channel and its layers (nullptr: unchanged in the chunk).
  void start(const unsigned char* raw, unsigned context, ArithmeticDecoder* rgb,
             ArithmeticDecoder* nir);
  void read(unsigned char* out, unsigned context);

 private:
  ArithmeticDecoder *rgb_layer_ = nullptr, *nir_layer_ = nullptr;
};

class Colour14Encoder : public Colour14Channels<RgbEncoder> {
 public:
  using Colour14Channels::Colour14Channels;
  void start(const unsigned char* raw, unsigned context);
  void write(const unsigned char* rec, unsigned context);
  // The layers' bytes (RGB, then near infrared), empty for one no point changed.
  std::vector<std::vector<unsigned char>> done();

 private:
  std::optional<ArithmeticEncoder> rgb_layer_, nir_layer_;
  bool rgb_changed_ = false, nir_changed_ = false;
};

// Extra bytes: a model and a last value a byte, a context a channel.
class Byte14State {
 public:
  explicit Byte14State(std::size_t bytes) : bytes_(bytes) {}

 protected:
  struct Context {
    std::vector<SymbolModel> models;
    std::vector<unsigned char> last;
  };
  void begin(const unsigned char* raw, unsigned context);
  // Switches to `context`; returns the context whose last value the point predicts from
  // (see Colour14Channels::use).
  unsigned use(unsigned context);

  std::size_t bytes_;
  std::array<std::optional<Context>, 4> contexts_;
  unsigned current_ = 0;
};

class Byte14Decoder : public Byte14State {
 public:
  using Byte14State::Byte14State;
  void start(const unsigned char* raw, unsigned context, std::vector<ArithmeticDecoder*> layers);
  void read(unsigned char* out, unsigned context);

 private:
  std::vector<ArithmeticDecoder*> layers_;
};

class Byte14Encoder : public Byte14State {
 public:
  using Byte14State::Byte14State;
  void start(const unsigned char* raw, unsigned context);
  void write(const unsigned char* rec, unsigned context);
  std::vector<std::vector<unsigned char>> done();

 private:
  std::vector<ArithmeticEncoder> layers_;
  std::vector<bool> changed_;
};

}  // namespace lsys::core::io
