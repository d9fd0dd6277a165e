// LASzip's POINT14 item, version 3 (see laz_point14.hpp).
#include "laz_point14.hpp"

#include <cstring>

namespace lsys::core::io {
namespace {

// The contexts of a point's return by its number of returns n (rows) and return number r
// (columns): six for x and y, eight levels for z.
constexpr unsigned char kReturnMap6[16][16] = {{0, 1, 2, 3, 4, 5, 3, 4, 4, 5, 5, 5, 5, 5, 5, 5},
                                               {1, 0, 1, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3},
                                               {2, 1, 2, 4, 4, 4, 4, 4, 4, 4, 4, 3, 3, 3, 3, 3},
                                               {3, 3, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
                                               {4, 3, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
                                               {5, 3, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
                                               {3, 3, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4},
                                               {4, 3, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4},
                                               {4, 3, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4},
                                               {5, 3, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4},
                                               {5, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4},
                                               {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 4, 4, 4},
                                               {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4, 4},
                                               {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4},
                                               {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5},
                                               {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5}};
unsigned return_level(unsigned n, unsigned r) {
  const unsigned d = n > r ? n - r : r - n;
  return d < 7 ? d : 7;
}

// A k's context: its even part, at most `cap`.
std::uint32_t k_context(std::uint32_t k, std::uint32_t cap) {
  return k < cap ? k & ~1u : cap;
}

std::int32_t wrap_add(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) + static_cast<std::uint32_t>(b));
}

SymbolModel& lazy(std::optional<SymbolModel>& m, std::uint32_t symbols) {
  if (!m) m.emplace(symbols);
  return *m;
}

// What a point's return says of the contexts: first (1), last (2), both (3) or neither (0).
unsigned first_last(unsigned r, unsigned n) {
  return (r == 1 ? 1u : 0u) + (r >= n ? 2u : 0u);
}

std::uint32_t flags_of(const Point14& p) {
  return static_cast<std::uint32_t>(p.edge << 5 | p.direction << 4 | p.class_flags);
}

}  // namespace

Point14 Point14::unpack(const unsigned char* rec) {
  Point14 p;
  std::memcpy(&p.x, rec, 4);
  std::memcpy(&p.y, rec + 4, 4);
  std::memcpy(&p.z, rec + 8, 4);
  std::memcpy(&p.intensity, rec + 12, 2);
  p.return_number = rec[14] & 15, p.returns = rec[14] >> 4;
  p.class_flags = rec[15] & 15, p.channel = (rec[15] >> 4) & 3;
  p.direction = (rec[15] >> 6) & 1, p.edge = rec[15] >> 7;
  p.classification = rec[16], p.user_data = rec[17];
  std::memcpy(&p.scan_angle, rec + 18, 2);
  std::memcpy(&p.source, rec + 20, 2);
  std::memcpy(&p.gps_bits, rec + 22, 8);
  return p;
}

void Point14::pack(unsigned char* rec) const {
  std::memcpy(rec, &x, 4);
  std::memcpy(rec + 4, &y, 4);
  std::memcpy(rec + 8, &z, 4);
  std::memcpy(rec + 12, &intensity, 2);
  rec[14] = static_cast<unsigned char>(return_number | returns << 4);
  rec[15] = static_cast<unsigned char>(class_flags | channel << 4 | direction << 6 | edge << 7);
  rec[16] = classification, rec[17] = user_data;
  std::memcpy(rec + 18, &scan_angle, 2);
  std::memcpy(rec + 20, &source, 2);
  std::memcpy(rec + 22, &gps_bits, 8);
}

Point14Context::Point14Context(const Point14& first)
    : last(first), changed{SymbolModel(128), SymbolModel(128), SymbolModel(128), SymbolModel(128),
                           SymbolModel(128), SymbolModel(128), SymbolModel(128), SymbolModel(128)} {
  last_z.fill(first.z);
  last_intensity.fill(first.intensity);
}

void Point14Decoder::start(const unsigned char* raw,
                           const std::array<ArithmeticDecoder*, kPoint14Layers>& layers) {
  layers_ = layers;
  begin(raw);
}

unsigned Point14Decoder::read(unsigned char* out) {
  ArithmeticDecoder& xy = *layers_[kXY];
  Point14Context* c = contexts_[current_].get();
  const unsigned lpr =
      first_last(c->last.return_number, c->last.returns) + (c->gps_changed ? 4 : 0);
  const std::uint32_t changed = xy.decode_symbol(c->changed[lpr]);
  unsigned context = 0;
  if (changed & (1u << 6)) {
    const unsigned channel = (current_ + xy.decode_symbol(c->channel) + 1) % 4;
    c = &use(channel, c->last);
    current_ = context = channel;
    c->last.channel = static_cast<std::uint8_t>(channel);
  }
  Point14& p = c->last;
  const bool source_changed = changed & (1u << 5), gps_changed = changed & (1u << 4),
             angle_changed = changed & (1u << 3);
  if (changed & (1u << 2))
    p.returns = static_cast<std::uint8_t>(xy.decode_symbol(lazy(c->returns[p.returns], 16)));
  const unsigned n = p.returns, last_r = p.return_number;
  unsigned r = last_r;
  switch (changed & 3) {
    case 1: r = (last_r + 1) % 16; break;
    case 2: r = (last_r + 15) % 16; break;
    case 3:
      r = gps_changed ? xy.decode_symbol(lazy(c->return_number[last_r], 16))
                      : (last_r + xy.decode_symbol(c->return_gps_same) + 2) % 16;
      break;
    default: break;
  }
  p.return_number = static_cast<std::uint8_t>(r);
  const unsigned m = kReturnMap6[n][r], l = return_level(n, r), cpr = first_last(r, n);
  const unsigned single = n == 1 ? 1 : 0, xy_context = m << 1 | (gps_changed ? 1 : 0);
  std::int32_t diff = c->dx.decompress(xy, c->x_median[xy_context].get(), single);
  p.x = wrap_add(p.x, diff);
  c->x_median[xy_context].add(diff);
  diff = c->dy.decompress(xy, c->y_median[xy_context].get(), single + k_context(c->dx.k(), 20));
  p.y = wrap_add(p.y, diff);
  c->y_median[xy_context].add(diff);
  if (ArithmeticDecoder* d = layers_[kZ]) {
    const std::uint32_t k = (c->dx.k() + c->dy.k()) / 2;
    p.z = c->z.decompress(*d, c->last_z[l], single + k_context(k, 18));
    c->last_z[l] = p.z;
  }
  if (ArithmeticDecoder* d = layers_[kClassification]) {
    const unsigned key = (p.classification & 0x1Fu) << 1 | (cpr == 3 ? 1 : 0);
    p.classification =
        static_cast<std::uint8_t>(d->decode_symbol(lazy(c->classification[key], 256)));
  }
  if (ArithmeticDecoder* d = layers_[kFlags]) {
    const std::uint32_t f = d->decode_symbol(lazy(c->flags[flags_of(p)], 64));
    p.edge = (f >> 5) & 1, p.direction = (f >> 4) & 1, p.class_flags = f & 15;
  }
  if (ArithmeticDecoder* d = layers_[kIntensity]) {
    std::uint16_t& last = c->last_intensity[cpr << 1 | (gps_changed ? 1 : 0)];
    last = static_cast<std::uint16_t>(c->intensity.decompress(*d, last, cpr));
    p.intensity = last;
  }
  if (ArithmeticDecoder* d = layers_[kScanAngle]; d && angle_changed)
    p.scan_angle =
        static_cast<std::int16_t>(c->scan_angle.decompress(*d, p.scan_angle, gps_changed));
  if (ArithmeticDecoder* d = layers_[kUserData])
    p.user_data =
        static_cast<std::uint8_t>(d->decode_symbol(lazy(c->user_data[p.user_data / 4], 256)));
  if (ArithmeticDecoder* d = layers_[kPointSource]; d && source_changed)
    p.source = static_cast<std::uint16_t>(c->source.decompress(*d, p.source, 0));
  if (ArithmeticDecoder* d = layers_[kGpsTime]; d && gps_changed) {
    unsigned char gps[8];
    gps_[current_]->read(*d, gps);
    std::memcpy(&p.gps_bits, gps, 8);
  }
  p.pack(out);
  c->gps_changed = gps_changed;
  return context;
}

void Point14Encoder::start(const unsigned char* raw) {
  for (auto& l : layers_) l.emplace();
  changed_.fill(false);
  begin(raw);
}

unsigned Point14Encoder::write(const unsigned char* rec) {
  const Point14 q = Point14::unpack(rec);
  ArithmeticEncoder& xy = *layers_[kXY];
  Point14Context* old = contexts_[current_].get();
  const unsigned lpr =
      first_last(old->last.return_number, old->last.returns) + (old->gps_changed ? 4 : 0);
  Point14Context* c = q.channel == current_ ? old : &use(q.channel, old->last);
  Point14& p = c->last;
  const unsigned last_r = p.return_number, r = q.return_number;
  const bool gps_changed = q.gps_bits != p.gps_bits;
  std::uint32_t changed = (q.channel != current_ ? 1u << 6 : 0) |
                          (q.source != p.source ? 1u << 5 : 0) | (gps_changed ? 1u << 4 : 0) |
                          (q.scan_angle != p.scan_angle ? 1u << 3 : 0) |
                          (q.returns != p.returns ? 1u << 2 : 0);
  changed |= r == last_r ? 0 : r == (last_r + 1) % 16 ? 1 : r == (last_r + 15) % 16 ? 2 : 3;
  xy.encode_symbol(old->changed[lpr], changed);
  unsigned context = 0;
  if (q.channel != current_) {
    context = q.channel;
    xy.encode_symbol(old->channel, (q.channel + 4 - current_ - 1) % 4);
    current_ = q.channel;
    p.channel = q.channel;
  }
  if (changed & (1u << 2)) {
    xy.encode_symbol(lazy(c->returns[p.returns], 16), q.returns);
    p.returns = q.returns;
  }
  if ((changed & 3) == 3) {
    if (gps_changed)
      xy.encode_symbol(lazy(c->return_number[last_r], 16), r);
    else
      xy.encode_symbol(c->return_gps_same, (r + 32 - last_r - 2) % 16);
  }
  p.return_number = q.return_number;
  const unsigned n = p.returns, m = kReturnMap6[n][r], l = return_level(n, r),
                 cpr = first_last(r, n);
  const unsigned single = n == 1 ? 1 : 0, xy_context = m << 1 | (gps_changed ? 1 : 0);
  std::int32_t diff = wrap_add(q.x, -p.x);
  c->dx.compress(xy, c->x_median[xy_context].get(), diff, single);
  c->x_median[xy_context].add(diff);
  diff = wrap_add(q.y, -p.y);
  c->dy.compress(xy, c->y_median[xy_context].get(), diff, single + k_context(c->dx.k(), 20));
  c->y_median[xy_context].add(diff);
  changed_[kZ] |= q.z != p.z;
  const std::uint32_t k = (c->dx.k() + c->dy.k()) / 2;
  c->z.compress(*layers_[kZ], c->last_z[l], q.z, single + k_context(k, 18));
  c->last_z[l] = q.z;
  changed_[kClassification] |= q.classification != p.classification;
  const unsigned key = (p.classification & 0x1Fu) << 1 | (cpr == 3 ? 1 : 0);
  layers_[kClassification]->encode_symbol(lazy(c->classification[key], 256), q.classification);
  changed_[kFlags] |= flags_of(q) != flags_of(p);
  layers_[kFlags]->encode_symbol(lazy(c->flags[flags_of(p)], 64), flags_of(q));
  changed_[kIntensity] |= q.intensity != p.intensity;
  std::uint16_t& last = c->last_intensity[cpr << 1 | (gps_changed ? 1 : 0)];
  c->intensity.compress(*layers_[kIntensity], last, q.intensity, cpr);
  last = q.intensity;
  if (changed & (1u << 3)) {
    changed_[kScanAngle] = true;
    c->scan_angle.compress(*layers_[kScanAngle], p.scan_angle, q.scan_angle, gps_changed);
  }
  changed_[kUserData] |= q.user_data != p.user_data;
  layers_[kUserData]->encode_symbol(lazy(c->user_data[p.user_data / 4], 256), q.user_data);
  if (changed & (1u << 5)) {
    changed_[kPointSource] = true;
    c->source.compress(*layers_[kPointSource], p.source, q.source, 0);
  }
  if (gps_changed) {
    changed_[kGpsTime] = true;
    gps_[current_]->write(*layers_[kGpsTime], rec + 22);
  }
  p = q;
  c->gps_changed = gps_changed;
  return context;
}

std::array<std::vector<unsigned char>, kPoint14Layers> Point14Encoder::done() {
  changed_[kXY] = true;
  std::array<std::vector<unsigned char>, kPoint14Layers> out;
  for (unsigned i = 0; i < kPoint14Layers; ++i)
    if (changed_[i]) out[i] = layers_[i]->done();
  return out;
}

}  // namespace lsys::core::io
