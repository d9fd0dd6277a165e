// LASzip's RGB14, RGBNIR14 and BYTE14 items, version 3 (see laz_items14.hpp).
#include "laz_items14.hpp"

#include <cstring>

namespace lsys::core::io {
namespace {

std::uint16_t uint16_at(const unsigned char* b) {
  return static_cast<std::uint16_t>(b[0] | b[1] << 8);
}

std::uint16_t read_nir(ArithmeticDecoder& d, NirState& s) {
  const std::uint32_t used = d.decode_symbol(s.used);
  std::uint32_t lo = s.last & 0xFF, hi = s.last >> 8;
  if (used & 1) lo = (d.decode_symbol(s.diff[0]) + lo) & 0xFF;
  if (used & 2) hi = (d.decode_symbol(s.diff[1]) + hi) & 0xFF;
  s.last = static_cast<std::uint16_t>(lo | hi << 8);
  return s.last;
}

void write_nir(ArithmeticEncoder& e, NirState& s, std::uint16_t v) {
  const std::uint32_t lo = v & 0xFF, hi = v >> 8, last_lo = s.last & 0xFF, last_hi = s.last >> 8;
  const std::uint32_t used = (lo != last_lo ? 1u : 0u) | (hi != last_hi ? 2u : 0u);
  e.encode_symbol(s.used, used);
  if (used & 1) e.encode_symbol(s.diff[0], (lo - last_lo) & 0xFF);
  if (used & 2) e.encode_symbol(s.diff[1], (hi - last_hi) & 0xFF);
  s.last = v;
}

}  // namespace

void Colour14Decoder::start(const unsigned char* raw, unsigned context, ArithmeticDecoder* rgb,
                            ArithmeticDecoder* nir) {
  rgb_layer_ = rgb, nir_layer_ = nir;
  begin(raw, context);
}

void Colour14Decoder::read(unsigned char* out, unsigned context) {
  const unsigned owner = use(context);
  RgbDecoder& rgb = *rgb_[current_];
  const std::array<std::uint16_t, 3> own = rgb.colour();
  rgb.set_colour(rgb_[owner]->colour());
  if (rgb_layer_)
    rgb.read(*rgb_layer_, out);
  else
    rgb.last(out);
  const std::array<std::uint16_t, 3> decoded = rgb.colour();
  rgb.set_colour(own);
  rgb_[owner]->set_colour(decoded);
  if (!nir_) return;
  NirState& n = *nirs_[current_];
  const std::uint16_t own_nir = n.last;
  n.last = nirs_[owner]->last;
  const std::uint16_t v = nir_layer_ ? read_nir(*nir_layer_, n) : n.last;
  n.last = own_nir;
  nirs_[owner]->last = v;
  out[6] = static_cast<unsigned char>(v), out[7] = static_cast<unsigned char>(v >> 8);
}

void Colour14Encoder::start(const unsigned char* raw, unsigned context) {
  rgb_layer_.emplace();
  if (nir_) nir_layer_.emplace();
  rgb_changed_ = nir_changed_ = false;
  begin(raw, context);
}

void Colour14Encoder::write(const unsigned char* rec, unsigned context) {
  const unsigned owner = use(context);
  RgbEncoder& rgb = *rgb_[current_];
  const std::array<std::uint16_t, 3> own = rgb.colour();
  rgb.set_colour(rgb_[owner]->colour());
  unsigned char last[6];
  rgb.last(last);
  rgb_changed_ = rgb_changed_ || std::memcmp(last, rec, 6) != 0;
  rgb.write(*rgb_layer_, rec);
  const std::array<std::uint16_t, 3> coded = rgb.colour();
  rgb.set_colour(own);
  rgb_[owner]->set_colour(coded);
  if (!nir_) return;
  NirState& n = *nirs_[current_];
  const std::uint16_t own_nir = n.last, v = uint16_at(rec + 6);
  n.last = nirs_[owner]->last;
  nir_changed_ = nir_changed_ || v != n.last;
  write_nir(*nir_layer_, n, v);
  n.last = own_nir;
  nirs_[owner]->last = v;
}

std::vector<std::vector<unsigned char>> Colour14Encoder::done() {
  std::vector<std::vector<unsigned char>> out(nir_ ? 2 : 1);
  if (rgb_changed_) out[0] = rgb_layer_->done();
  if (nir_ && nir_changed_) out[1] = nir_layer_->done();
  return out;
}

void Byte14State::begin(const unsigned char* raw, unsigned context) {
  for (auto& c : contexts_) c.reset();
  current_ = context;
  Context& c = contexts_[context].emplace();
  c.models.assign(bytes_, SymbolModel(256));
  c.last.assign(raw, raw + bytes_);
}

unsigned Byte14State::use(unsigned context) {
  unsigned owner = current_;
  if (context != current_) {
    if (!contexts_[context]) {
      const std::vector<unsigned char> last = contexts_[current_]->last;
      Context& c = contexts_[context].emplace();
      c.models.assign(bytes_, SymbolModel(256));
      c.last = last;
      owner = context;
    }
    current_ = context;
  }
  return owner;
}

void Byte14Decoder::start(const unsigned char* raw, unsigned context,
                          std::vector<ArithmeticDecoder*> layers) {
  begin(raw, context);
  layers_ = std::move(layers);
}

void Byte14Decoder::read(unsigned char* out, unsigned context) {
  const unsigned owner = use(context);
  std::vector<SymbolModel>& models = contexts_[current_]->models;
  std::vector<unsigned char>& last = contexts_[owner]->last;
  for (std::size_t i = 0; i < bytes_; ++i) {
    if (layers_[i])
      last[i] = static_cast<unsigned char>(last[i] + layers_[i]->decode_symbol(models[i]));
    out[i] = last[i];
  }
}

void Byte14Encoder::start(const unsigned char* raw, unsigned context) {
  begin(raw, context);
  layers_.assign(bytes_, ArithmeticEncoder());
  changed_.assign(bytes_, false);
}

void Byte14Encoder::write(const unsigned char* rec, unsigned context) {
  const unsigned owner = use(context);
  std::vector<SymbolModel>& models = contexts_[current_]->models;
  std::vector<unsigned char>& last = contexts_[owner]->last;
  for (std::size_t i = 0; i < bytes_; ++i) {
    if (rec[i] != last[i]) changed_[i] = true;
    layers_[i].encode_symbol(models[i], static_cast<unsigned char>(rec[i] - last[i]));
    last[i] = rec[i];
  }
}

std::vector<std::vector<unsigned char>> Byte14Encoder::done() {
  std::vector<std::vector<unsigned char>> out(bytes_);
  for (std::size_t i = 0; i < bytes_; ++i)
    if (changed_[i]) out[i] = layers_[i].done();
  return out;
}

}  // namespace lsys::core::io
