// A small E57 writer of the tests' own, written from ASTM E2807 apart from lsys's reader (it
// shares no code with core/src/io): scans of cartesian or spherical points, coded as scaled
// integers or floats, with invalid states, colours and a pose, in data packets of a chosen
// size so that values straddle packets, with an index packet and an empty packet among them.
// `e57_logical` gives the file's bytes before the checksums are added, so that a test can
// change them and still hand the reader pages with good checksums (`e57_paged`).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace lsys::test {

struct E57Scan {
  bool spherical = false;  // points are (range, azimuth, elevation)
  enum class Coding { Scaled, Float32, Float64 } coding = Coding::Scaled;
  double scale = 0.001;                           // Scaled: the coordinates' step
  long long minimum = -100000, maximum = 100000;  // Scaled: the raw bounds
  std::vector<std::array<double, 3>> points;      // local: x y z, or range azimuth elevation
  std::vector<int> invalid;                       // a state a point (0 valid), or empty
  std::vector<std::array<int, 3>> rgb;            // 0..255, or empty
  std::vector<int> colour_invalid;                // isColorInvalid a point, or empty
  std::vector<int> intensity;                     // 0..4095 (limits 0 to 2047.5), or empty
  std::vector<std::string> notes;                 // a String field "note" a point, or empty
  std::array<double, 4> rotation = {1, 0, 0, 0};  // w x y z
  std::array<double, 3> translation = {0, 0, 0};
  std::size_t stream_bytes = 60;  // at most this many bytes of each field in a packet
  long long record_count = -1;    // the XML's recordCount, when not the points' number
};

// Writes bits least significant first.
class BitWriter {
 public:
  void put(std::uint64_t value, unsigned bits) {
    for (unsigned b = 0; b < bits; ++b) {
      if (used_ % 8 == 0) bytes_.push_back(0);
      if ((value >> b) & 1) bytes_.back() = static_cast<char>(bytes_.back() | (1 << (used_ % 8)));
      ++used_;
    }
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
  std::size_t used_ = 0;
};

inline void put_u(std::string& b, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) b += static_cast<char>((v >> (8 * i)) & 0xff);
}

inline unsigned bits_needed(long long lo, long long hi) {
  unsigned n = 0;
  for (std::uint64_t r = static_cast<std::uint64_t>(hi) - static_cast<std::uint64_t>(lo); r > 0;
       r >>= 1)
    ++n;
  return n;
}

// Rounds a coordinate to the scan's coding, as the reader will see it.
inline double coded(const E57Scan& s, double v) {
  switch (s.coding) {
    case E57Scan::Coding::Scaled: return static_cast<double>(std::llround(v / s.scale)) * s.scale;
    case E57Scan::Coding::Float32: return static_cast<float>(v);
    case E57Scan::Coding::Float64: break;
  }
  return v;
}

// Where a scan's points land: the coded local point, turned by the pose's unit quaternion
// (written out as its rotation matrix) and moved by its translation.
inline std::array<double, 3> world(const E57Scan& s, const std::array<double, 3>& local) {
  std::array<double, 3> c = {coded(s, local[0]), coded(s, local[1]), coded(s, local[2])};
  if (s.spherical) {
    const double r = c[0], a = c[1], e = c[2];
    c = {r * std::cos(e) * std::cos(a), r * std::cos(e) * std::sin(a), r * std::sin(e)};
  }
  auto [w, x, y, z] = s.rotation;
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  w /= n, x /= n, y /= n, z /= n;
  const double m[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  std::array<double, 3> out{};
  for (int i = 0; i < 3; ++i)
    out[i] = m[i][0] * c[0] + m[i][1] * c[1] + m[i][2] * c[2] + s.translation[i];
  return out;
}

struct E57Logical {
  std::string bytes;       // logical: the pages' data without their checksums
  std::size_t xml_at = 0;  // logical offset of the XML section
};

inline std::uint64_t physical(std::uint64_t logical) {
  return logical / 1020 * 1024 + logical % 1020;
}

namespace detail {

inline std::string fields_xml(const E57Scan& s) {
  static const char* const kCartesian[3] = {"cartesianX", "cartesianY", "cartesianZ"};
  static const char* const kSpherical[3] = {"sphericalRange", "sphericalAzimuth",
                                            "sphericalElevation"};
  std::string x;
  for (int k = 0; k < 3; ++k) {
    const char* name = (s.spherical ? kSpherical : kCartesian)[k];
    if (s.coding == E57Scan::Coding::Scaled)
      x +=
          fmt::format("<{0} type=\"ScaledInteger\" minimum=\"{1}\" maximum=\"{2}\" scale=\"{3}\"/>",
                      name, s.minimum, s.maximum, s.scale);
    else
      x += fmt::format("<{} type=\"Float\" precision=\"{}\"/>", name,
                       s.coding == E57Scan::Coding::Float32 ? "single" : "double");
  }
  if (!s.invalid.empty())
    x += fmt::format("<{}InvalidState type=\"Integer\" minimum=\"0\" maximum=\"2\"/>",
                     s.spherical ? "spherical" : "cartesian");
  if (!s.rgb.empty())
    x += "<colorRed type=\"Integer\" minimum=\"0\" maximum=\"255\"/>"
         "<colorGreen type=\"Integer\" minimum=\"0\" maximum=\"255\"/>"
         "<colorBlue type=\"Integer\" minimum=\"0\" maximum=\"255\"/>";
  if (!s.colour_invalid.empty())
    x += "<isColorInvalid type=\"Integer\" minimum=\"0\" maximum=\"1\"/>";
  if (!s.intensity.empty()) x += "<intensity type=\"Integer\" minimum=\"0\" maximum=\"4095\"/>";
  if (!s.notes.empty()) x += "<note type=\"String\"/>";
  x += "<rowIndex type=\"Integer\" minimum=\"0\" maximum=\"9\"/>";  // a field nobody reads
  return x;
}

// The fields' bytestreams, in the prototype's order.
inline std::vector<std::string> streams(const E57Scan& s) {
  std::vector<BitWriter> w(3);
  for (const auto& p : s.points)
    for (int k = 0; k < 3; ++k) {
      if (s.coding == E57Scan::Coding::Scaled) {
        const long long raw = std::llround(p[k] / s.scale);
        w[k].put(static_cast<std::uint64_t>(raw - s.minimum), bits_needed(s.minimum, s.maximum));
      } else if (s.coding == E57Scan::Coding::Float32) {
        const float f = static_cast<float>(p[k]);
        std::uint32_t u;
        std::memcpy(&u, &f, 4);
        w[k].put(u, 32);
      } else {
        std::uint64_t u;
        std::memcpy(&u, &p[k], 8);
        w[k].put(u, 64);
      }
    }
  const auto add = [&](const auto& values, unsigned bits) {
    w.emplace_back();
    for (int v : values) w.back().put(static_cast<std::uint64_t>(v), bits);
  };
  if (!s.invalid.empty()) add(s.invalid, 2);
  for (int c = 0; c < 3 && !s.rgb.empty(); ++c) {
    std::vector<int> channel;
    for (const auto& rgb : s.rgb) channel.push_back(rgb[c]);
    add(channel, 8);
  }
  if (!s.colour_invalid.empty()) add(s.colour_invalid, 1);
  if (!s.intensity.empty()) add(s.intensity, 12);
  if (!s.notes.empty()) {  // a byte of 2 x length up to 127, else eight of 2 x length + 1
    w.emplace_back();
    for (const std::string& note : s.notes) {
      if (note.size() < 128)
        w.back().put(2 * note.size(), 8);
      else
        w.back().put(2 * note.size() + 1, 64);
      for (char ch : note) w.back().put(static_cast<unsigned char>(ch), 8);
    }
  }
  std::vector<int> rows;
  for (std::size_t i = 0; i < s.points.size(); ++i) rows.push_back(static_cast<int>(i % 10));
  add(rows, 4);
  std::vector<std::string> out;
  for (BitWriter& b : w) out.push_back(b.bytes());
  return out;
}

inline std::string index_packet() {
  std::string p;
  p += '\0', p += '\0';
  put_u(p, 16 - 1, 2);
  put_u(p, 0, 2);  // no entries
  p.append(10, '\0');
  return p;
}

inline std::string empty_packet() {
  std::string p;
  p += '\x02', p += '\0';
  put_u(p, 8 - 1, 2);
  p.append(4, '\0');
  return p;
}

// Appends a scan's binary section to `b`: its header, then data packets, with an index
// packet after the first and an empty packet after the second.
inline void section(const E57Scan& s, std::string& b) {
  const std::size_t start = b.size();
  b.append(32, '\0');
  const std::vector<std::string> fields = streams(s);
  std::size_t index_at = 0;
  std::vector<std::size_t> taken(fields.size(), 0);
  bool more = true;
  for (int packet = 0; more; ++packet) {
    std::string p;
    p += '\x01', p += '\0';
    put_u(p, 0, 2);
    put_u(p, fields.size(), 2);
    std::vector<std::size_t> n(fields.size());
    for (std::size_t f = 0; f < fields.size(); ++f) {
      n[f] = std::min(s.stream_bytes, fields[f].size() - taken[f]);
      put_u(p, n[f], 2);
    }
    for (std::size_t f = 0; f < fields.size(); ++f) {
      p += fields[f].substr(taken[f], n[f]);
      taken[f] += n[f];
    }
    while (p.size() % 4) p += '\0';
    const std::uint64_t length = p.size() - 1;
    p[2] = static_cast<char>(length & 0xff), p[3] = static_cast<char>(length >> 8);
    b += p;
    if (packet == 0) index_at = b.size(), b += index_packet();
    if (packet == 1) b += empty_packet();
    more = false;
    for (std::size_t f = 0; f < fields.size(); ++f) more = more || taken[f] < fields[f].size();
  }
  std::string h;
  h += '\x01';
  h.append(7, '\0');
  put_u(h, b.size() - start, 8);
  put_u(h, physical(start + 32), 8);
  put_u(h, physical(index_at), 8);
  b.replace(start, 32, h);
}

}  // namespace detail

// The file's logical bytes: the header (its lengths and offsets filled in), each scan's
// section, then the XML section (`xml` replaces it when given).
inline E57Logical e57_logical(const std::vector<E57Scan>& scans, const std::string& xml = "") {
  E57Logical out;
  std::string& b = out.bytes;
  b.append(48, '\0');
  std::string scans_xml;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const E57Scan& s = scans[i];
    while (b.size() % 4) b += '\0';
    const std::size_t at = b.size();
    detail::section(s, b);
    std::string limits;
    if (!s.rgb.empty())
      limits =
          "<colorLimits type=\"Structure\"><colorRedMinimum type=\"Integer\"/>"
          "<colorRedMaximum type=\"Integer\">255</colorRedMaximum><colorGreenMinimum "
          "type=\"Integer\">0</colorGreenMinimum><colorGreenMaximum type=\"Integer\">255"
          "</colorGreenMaximum><colorBlueMinimum type=\"Integer\">0</colorBlueMinimum>"
          "<colorBlueMaximum type=\"Integer\">255</colorBlueMaximum></colorLimits>";
    if (!s.intensity.empty())
      limits +=
          "<intensityLimits type=\"Structure\"><intensityMinimum type=\"Float\">0"
          "</intensityMinimum><intensityMaximum type=\"Float\">2047.5</intensityMaximum>"
          "</intensityLimits>";
    const long long count =
        s.record_count >= 0 ? s.record_count : static_cast<long long>(s.points.size());
    scans_xml += fmt::format(
        "<vectorChild type=\"Structure\">\n<guid type=\"String\"><![CDATA[{{scan-{0}}}]]></guid>\n"
        "<name type=\"String\"><![CDATA[scan {0}]]></name>\n{1}"
        "<pose type=\"Structure\"><rotation type=\"Structure\"><w type=\"Float\">{2:.17g}</w>"
        "<x type=\"Float\">{3:.17g}</x><y type=\"Float\">{4:.17g}</y><z type=\"Float\">{5:.17g}</z>"
        "</rotation><translation type=\"Structure\"><x type=\"Float\">{6:.17g}</x>"
        "<y type=\"Float\">{7:.17g}</y><z type=\"Float\">{8:.17g}</z></translation></pose>\n"
        "<points type=\"CompressedVector\" fileOffset=\"{9}\" recordCount=\"{10}\">"
        "<prototype type=\"Structure\">{11}</prototype>"
        "<codecs type=\"Vector\" allowHeterogeneousChildren=\"1\"/></points>\n</vectorChild>\n",
        i + 1, limits, s.rotation[0], s.rotation[1], s.rotation[2], s.rotation[3], s.translation[0],
        s.translation[1], s.translation[2], physical(at), count, detail::fields_xml(s));
  }
  out.xml_at = b.size();
  b += xml.empty() ? "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                     "<e57Root type=\"Structure\" xmlns=\"http://www.astm.org/COMMIT/E57/"
                     "2010-e57-v1.0\">\n<formatName type=\"String\"><![CDATA[ASTM E57 3D "
                     "Imaging Data File]]></formatName>\n<versionMajor type=\"Integer\">1"
                     "</versionMajor><versionMinor type=\"Integer\"/>\n"
                     "<data3D type=\"Vector\" allowHeterogeneousChildren=\"1\">\n" +
                         scans_xml +
                         "</data3D>\n<images2D type=\"Vector\" "
                         "allowHeterogeneousChildren=\"1\"/>\n</e57Root>\n"
                   : xml;
  const std::size_t xml_length = b.size() - out.xml_at;
  b.resize((b.size() + 1019) / 1020 * 1020, '\0');
  std::string h = "ASTM-E57";
  put_u(h, 1, 4), put_u(h, 0, 4);
  put_u(h, b.size() / 1020 * 1024, 8);
  put_u(h, physical(out.xml_at), 8);
  put_u(h, xml_length, 8);
  put_u(h, 1024, 8);
  b.replace(0, 48, h);
  return out;
}

// CRC-32C, bit by bit.
inline std::uint32_t e57_crc(const char* data, std::size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= static_cast<unsigned char>(data[i]);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0x82F63B78u & (0u - (c & 1u)));
  }
  return ~c;
}

// The file: every 1020 logical bytes followed by their CRC-32C, big-endian.
inline std::string e57_paged(const std::string& logical) {
  std::string out;
  for (std::size_t at = 0; at < logical.size(); at += 1020) {
    out += logical.substr(at, 1020);
    const std::uint32_t c = e57_crc(logical.data() + at, 1020);
    for (int k = 3; k >= 0; --k) out += static_cast<char>((c >> (8 * k)) & 0xff);
  }
  return out;
}

inline std::string e57_file(const std::vector<E57Scan>& scans) {
  return e57_paged(e57_logical(scans).bytes);
}

}  // namespace lsys::test
