// The E57 reader: every scan of `/data3D`, its points from their compressed vector with the
// scan's pose applied (a rotation quaternion w x y z, then a translation), in the file's order.
// Points are cartesianX/Y/Z, or sphericalRange/Azimuth/Elevation (x = r cos e cos a,
// y = r cos e sin a, z = r sin e); a point whose cartesianInvalidState (or
// sphericalInvalidState) is not 0 has no position and is passed over, as are points with no
// return in other formats. colorRed/Green/Blue and intensity are scaled to 0..1 by the scan's
// colorLimits and intensityLimits (else the fields' bounds); a point whose isColorInvalid (or
// isIntensityInvalid) is set has no colour (or intensity).
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include "e57_file.hpp"
#include "e57_points.hpp"
#include "e57_xml.hpp"
#include "readers.hpp"

namespace lsys::core::io {
namespace {

struct Pose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

Pose pose_of(const XmlElement& scan, const std::string& what) {
  Pose pose;
  const XmlElement* p = scan.child("pose");
  if (p == nullptr) return pose;
  if (const XmlElement* r = p->child("rotation")) {
    const Eigen::Quaterniond q(
        e57_child_number(*r, "w", 1, what), e57_child_number(*r, "x", 0, what),
        e57_child_number(*r, "y", 0, what), e57_child_number(*r, "z", 0, what));
    if (!(q.norm() > 1e-9))
      fail(fmt::format("{}: pose: the rotation quaternion is zero (XML line {})", what, r->line));
    pose.rotation = q.normalized().toRotationMatrix();
  }
  if (const XmlElement* t = p->child("translation"))
    pose.translation = {e57_child_number(*t, "x", 0, what), e57_child_number(*t, "y", 0, what),
                        e57_child_number(*t, "z", 0, what)};
  return pose;
}

// Where each field a point needs lies in the record (nullopt when it has none).
struct Roles {
  std::optional<std::size_t> x, y, z, range, azimuth, elevation, invalid, colour[3], colour_invalid,
      intensity, intensity_invalid;
  bool spherical = false;
  double colour_min[3] = {0, 0, 0}, colour_span[3] = {1, 1, 1};
  double intensity_min = 0, intensity_span = 1;
};

std::optional<std::size_t> find(const std::vector<E57Field>& fields, std::string_view name) {
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (fields[i].name == name) return i;
  return std::nullopt;
}

// The bounds a field's values are scaled to 0..1 by: the scan's limits (`limits`, its children
// `<name>Minimum` and `<name>Maximum`), else the field's own bounds (0..1 for a float with
// none). Returns the minimum and the span.
std::pair<double, double> scale_of(const E57Field& f, const XmlElement* limits,
                                   const std::string& name, const std::string& what) {
  const bool is_float = f.kind == E57Field::Kind::Float;
  double lo = is_float ? f.float_minimum : static_cast<double>(f.minimum);
  double hi = is_float ? f.float_maximum : static_cast<double>(f.maximum);
  if (is_float && lo == hi) lo = 0, hi = 1;
  if (limits != nullptr) {
    lo = e57_child_number(*limits, name + "Minimum", lo, what);
    hi = e57_child_number(*limits, name + "Maximum", hi, what);
  }
  return {lo, hi > lo ? hi - lo : 1};
}

Roles roles_of(const XmlElement& scan, const std::vector<E57Field>& fields,
               const std::string& what) {
  Roles r;
  r.x = find(fields, "cartesianX");
  r.y = find(fields, "cartesianY");
  r.z = find(fields, "cartesianZ");
  if (r.x && r.y && r.z) {
    r.invalid = find(fields, "cartesianInvalidState");
  } else {
    r.range = find(fields, "sphericalRange");
    r.azimuth = find(fields, "sphericalAzimuth");
    r.elevation = find(fields, "sphericalElevation");
    if (!(r.range && r.azimuth && r.elevation))
      fail(
          fmt::format("{}: its points have neither cartesianX, Y and Z nor sphericalRange, "
                      "Azimuth and Elevation",
                      what));
    r.spherical = true;
    r.invalid = find(fields, "sphericalInvalidState");
  }
  r.intensity = find(fields, "intensity");
  if (r.intensity) {
    std::tie(r.intensity_min, r.intensity_span) =
        scale_of(fields[*r.intensity], scan.child("intensityLimits"), "intensity", what);
    r.intensity_invalid = find(fields, "isIntensityInvalid");
  }
  static constexpr const char* kColours[3] = {"Red", "Green", "Blue"};
  for (int c = 0; c < 3; ++c) {
    const std::string name = fmt::format("color{}", kColours[c]);
    r.colour[c] = find(fields, name);
    if (!r.colour[c]) return r;
    std::tie(r.colour_min[c], r.colour_span[c]) =
        scale_of(fields[*r.colour[c]], scan.child("colorLimits"), name, what);
  }
  r.colour_invalid = find(fields, "isColorInvalid");
  return r;
}

void read_scan(E57Pages& pages, const XmlElement& scan, const std::string& what, Sink& sink) {
  const XmlElement* points = scan.child("points");
  if (points == nullptr || points->type() != "CompressedVector")
    fail(fmt::format("{}: {} has no points (a CompressedVector)", pages.path(), what));
  const std::string where = fmt::format("{}: {}", pages.path(), what);
  const long long offset = e57_integer_attribute(*points, "fileOffset", -1, where);
  const long long records = e57_integer_attribute(*points, "recordCount", -1, where);
  if (offset < 0 || records < 0)
    fail(fmt::format("{}'s points lack a fileOffset or recordCount (XML line {})", where,
                     points->line));
  const XmlElement* prototype = points->child("prototype");
  if (prototype == nullptr) fail(fmt::format("{}'s points have no prototype", where));
  const std::vector<E57Field> fields = e57_fields(*prototype, where);
  const Roles r = roles_of(scan, fields, where);
  const Pose pose = pose_of(scan, where);
  std::uint64_t record = 0;
  read_e57_records(
      pages, static_cast<std::uint64_t>(offset), static_cast<std::uint64_t>(records), fields, what,
      [&](const std::vector<std::vector<double>>& c, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i, ++record) {
          if (r.invalid && c[*r.invalid][i] != 0) continue;
          Eigen::Vector3d p;
          if (r.spherical) {
            const double range = c[*r.range][i], a = c[*r.azimuth][i], e = c[*r.elevation][i];
            p = {range * std::cos(e) * std::cos(a), range * std::cos(e) * std::sin(a),
                 range * std::sin(e)};
          } else {
            p = {c[*r.x][i], c[*r.y][i], c[*r.z][i]};
          }
          p = pose.rotation * p + pose.translation;
          Sink::Rgb rgb;
          const bool coloured = r.colour[2] && !(r.colour_invalid && c[*r.colour_invalid][i] != 0);
          if (coloured)
            for (int k = 0; k < 3; ++k)
              rgb[k] =
                  static_cast<float>((c[*r.colour[k]][i] - r.colour_min[k]) / r.colour_span[k]);
          Sink::Attributes a;
          if (r.intensity && !(r.intensity_invalid && c[*r.intensity_invalid][i] != 0))
            a.intensity = static_cast<float>(
                std::clamp((c[*r.intensity][i] - r.intensity_min) / r.intensity_span, 0.0, 1.0));
          if (const char* why = sink.add(p, coloured ? &rgb : nullptr, a))
            fail(fmt::format("{}: {}, point {}: {}", pages.path(), what, record + 1, why));
        }
      });
}

}  // namespace

void read_e57(MappedFile& file, Sink& sink) {
  E57Pages pages(file);
  const E57Header& h = pages.header();
  if (h.xml_length > file.bytes().size())
    fail(fmt::format("{}: header: an XML section of {} bytes in a file of {}", file.path(),
                     h.xml_length, file.bytes().size()));
  std::string xml(h.xml_length, '\0');
  pages.read(h.xml_offset, xml.size(), xml.data(), "the XML section");
  const XmlElement root = parse_xml(xml, file.path() + ": the XML section");
  const XmlElement* data3d = root.child("data3D");
  if (data3d == nullptr || data3d->children.empty())
    fail(fmt::format("{}: the file holds no scans (no data3D in its XML)", file.path()));
  std::uint64_t records = 0;
  for (const XmlElement& scan : data3d->children)
    if (const XmlElement* points = scan.child("points"))
      records += static_cast<std::uint64_t>(
          std::max(0LL, e57_integer_attribute(*points, "recordCount", 0, file.path())));
  sink.reserve(std::min<std::uint64_t>(records, file.bytes().size()));
  for (std::size_t s = 0; s < data3d->children.size(); ++s)
    read_scan(pages, data3d->children[s], fmt::format("scan {}", s + 1), sink);
  sink.scale_colours(1);
}

}  // namespace lsys::core::io
