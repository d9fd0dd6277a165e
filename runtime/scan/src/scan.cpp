// scan(): one Embree device and scene per call, wood and leaves its two geometries; work
// items are chunks of rows of one station, traced by a pool of std::threads into per-chunk
// buffers that are concatenated in (station, row) order, so the cloud does not depend on the
// thread count.
#include "lsys/scan/scan.hpp"

#include "lsys/core/random.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <thread>

#include <fmt/format.h>

#include "lsys/core/limits.hpp"

namespace lsys::scan {

using core::CounterStream;

namespace {

using Eigen::Vector3d;

constexpr int kChunkRows = 16;
constexpr float kMiss = std::numeric_limits<float>::infinity();

enum Draw : std::uint64_t { kDropout = 0, kNoise = 1 /* and 2 */, kMixed = 3 };

// The geometry IDs of the scene: what a ray hit first.
enum Part : unsigned { kWood = 0, kLeaves = 1 };

struct Bounds {
  Vector3d min, max;
};

// Whether a mesh has triangles; a ScanError when its arrays are not whole triples.
bool has_triangles(const mesh::Mesh& m) {
  if (m.positions.size() % 3 != 0 || m.indices.size() % 3 != 0)
    throw ScanError("scan: a mesh's positions or indices do not come in threes");
  return !m.indices.empty();
}

// The box around the vertices of those of the two meshes that have triangles.
Bounds mesh_bounds(const mesh::Mesh& wood, const mesh::Mesh& leaves) {
  Bounds b{Vector3d::Constant(std::numeric_limits<double>::infinity()),
           Vector3d::Constant(-std::numeric_limits<double>::infinity())};
  bool any = false;
  for (const mesh::Mesh* m : {&wood, &leaves}) {
    if (!has_triangles(*m)) continue;
    any = true;
    for (std::size_t i = 0; i < m->positions.size(); i += 3) {
      const Vector3d p(m->positions[i], m->positions[i + 1], m->positions[i + 2]);
      if (!p.allFinite()) throw ScanError("scan: the mesh has a vertex that is not finite");
      b.min = b.min.cwiseMin(p);
      b.max = b.max.cwiseMax(p);
    }
  }
  if (!any || !b.min.allFinite()) throw ScanError("scan: the mesh has no triangles");
  return b;
}

void check(const ScanOptions& o) {
  if (o.stations < 1 || o.stations > 255)
    throw ScanError(fmt::format("scan: stations must be 1 to 255, not {}", o.stations));
  if (!(o.distance >= 0) || !std::isfinite(o.distance))
    throw ScanError("scan: the station distance must be finite and >= 0");
  if (!(o.angular_step_deg > 0) || !std::isfinite(o.angular_step_deg))
    throw ScanError("scan: the angular step must be > 0");
  if (!(o.noise_sigma >= 0) || !std::isfinite(o.noise_sigma))
    throw ScanError("scan: the noise sigma must be finite and >= 0");
  if (!(o.dropout >= 0 && o.dropout <= 1))
    throw ScanError("scan: the drop-out probability must be in [0, 1]");
}

std::vector<Vector3d> stations_for(const Bounds& b, const ScanOptions& o) {
  const Vector3d size = b.max - b.min, centre = (b.min + b.max) / 2;
  const double height = size.z();
  const double horizontal_radius = std::hypot(size.x(), size.y()) / 2;
  const double d = o.distance > 0 ? o.distance : 2.5 * horizontal_radius + height / 2;
  const double z = b.min.z() + std::min(1.5, height / 2);
  std::vector<Vector3d> s;
  for (int k = 0; k < o.stations; ++k) {
    const double a = -std::numbers::pi / 2 + 2 * std::numbers::pi * k / o.stations;
    s.emplace_back(centre.x() + d * std::cos(a), centre.y() + d * std::sin(a), z);
  }
  return s;
}

// The azimuth × elevation grid of one station: the directions that can reach the box.
struct Grid {
  Vector3d origin;
  int rows = 0, cols = 0;
  std::vector<double> cos_az, sin_az, cos_el, sin_el;

  Vector3d direction(int row, int col) const {
    return {cos_el[row] * cos_az[col], cos_el[row] * sin_az[col], sin_el[row]};
  }
};

int steps_over(double extent, double step) {
  const double n = std::ceil(extent / step - 1e-9) + 1;
  if (n > 1e7) throw ScanError("scan: the angular step is too small for this panorama");
  return static_cast<int>(n);
}

Grid grid_for(const Vector3d& s, const Bounds& b, double step) {
  constexpr double kPi = std::numbers::pi;
  const double dx = std::max({b.min.x() - s.x(), 0.0, s.x() - b.max.x()});
  const double dy = std::max({b.min.y() - s.y(), 0.0, s.y() - b.max.y()});
  const double near_xy = std::hypot(dx, dy);  // horizontal distance to the box
  double az0 = -kPi, az1 = kPi, el0 = -kPi / 2, el1 = kPi / 2;
  bool full_turn = true;
  if (near_xy > 0) {  // outside the box's footprint: less than half a turn of azimuth
    full_turn = false;
    const Vector3d c = (b.min + b.max) / 2;
    const double centre = std::atan2(c.y() - s.y(), c.x() - s.x());
    double lo = 0, hi = 0;
    for (double x : {b.min.x(), b.max.x()})
      for (double y : {b.min.y(), b.max.y()}) {
        const double a = std::remainder(std::atan2(y - s.y(), x - s.x()) - centre, 2 * kPi);
        lo = std::min(lo, a);
        hi = std::max(hi, a);
      }
    az0 = centre + lo;
    az1 = centre + hi;
    // The steepest directions to the box pass over its nearest footprint point.
    el0 = std::atan2(b.min.z() - s.z(), near_xy);
    el1 = std::atan2(b.max.z() - s.z(), near_xy);
  }
  Grid g;
  g.origin = s;
  g.cols = full_turn ? steps_over(2 * kPi, step) - 1 : steps_over(az1 - az0, step);
  g.rows = steps_over(el1 - el0, step);
  for (int c = 0; c < g.cols; ++c) {
    const double a = az0 + c * step;
    g.cos_az.push_back(std::cos(a));
    g.sin_az.push_back(std::sin(a));
  }
  for (int r = 0; r < g.rows; ++r) {
    const double e = std::min(el0 + r * step, el1 + step / 2);
    g.cos_el.push_back(std::cos(e));
    g.sin_el.push_back(std::sin(e));
  }
  return g;
}

struct DeviceDeleter {
  void operator()(RTCDevice d) const { rtcReleaseDevice(d); }
};
struct SceneDeleter {
  void operator()(RTCScene s) const { rtcReleaseScene(s); }
};
using DevicePtr = std::unique_ptr<RTCDeviceTy, DeviceDeleter>;
using ScenePtr = std::unique_ptr<RTCSceneTy, SceneDeleter>;

void check_device(RTCDevice d, const char* what) {
  const RTCError e = rtcGetDeviceError(d);
  if (e != RTC_ERROR_NONE)
    throw ScanError(fmt::format("scan: Embree failed to {} (error {})", what, static_cast<int>(e)));
}

// The mesh as the scene's geometry `part`; nothing when it has no triangles.
void attach(RTCDevice device, RTCScene scene, const mesh::Mesh& m, Part part) {
  if (!has_triangles(m)) return;
  const std::size_t nv = m.vertex_count(), nt = m.triangle_count();
  for (std::uint32_t i : m.indices)
    if (i >= nv) throw ScanError("scan: the mesh has an index past its vertices");
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  check_device(device, "create a geometry");
  // Embree's own buffers are padded so that it may read the last vertex as 16 bytes.
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                        RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
  auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
  if (!v || !t) {
    rtcReleaseGeometry(geometry);
    check_device(device, "allocate the mesh buffers");
    throw ScanError("scan: Embree failed to allocate the mesh buffers");
  }
  std::copy(m.positions.begin(), m.positions.end(), v);
  std::copy(m.indices.begin(), m.indices.end(), t);
  rtcCommitGeometry(geometry);
  rtcAttachGeometryByID(scene, geometry, part);
  rtcReleaseGeometry(geometry);
  check_device(device, "attach a mesh");
}

ScenePtr build_scene(RTCDevice device, const mesh::Mesh& wood, const mesh::Mesh& leaves) {
  ScenePtr scene(rtcNewScene(device));
  check_device(device, "create a scene");
  rtcSetSceneBuildQuality(scene.get(), RTC_BUILD_QUALITY_HIGH);
  attach(device, scene.get(), wood, kWood);
  attach(device, scene.get(), leaves, kLeaves);
  rtcCommitScene(scene.get());
  check_device(device, "build the scene");
  return scene;
}

// What a ray hit first: its distance (kMiss where it hits nothing) and which part.
struct Hit {
  float range = kMiss;
  unsigned part = RTC_INVALID_GEOMETRY_ID;
};

// Traces one row: the first hit of every column.
void trace_row(RTCScene scene, const Grid& g, int row, Hit* hits) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) int valid[16];
  RTCRayHit16 rh;
  for (int c0 = 0; c0 < g.cols; c0 += 16) {
    const int n = std::min(16, g.cols - c0);
    for (int i = 0; i < 16; ++i) {
      valid[i] = i < n ? -1 : 0;
      const Vector3d d = g.direction(row, c0 + std::min(i, n - 1));
      rh.ray.org_x[i] = static_cast<float>(g.origin.x());
      rh.ray.org_y[i] = static_cast<float>(g.origin.y());
      rh.ray.org_z[i] = static_cast<float>(g.origin.z());
      rh.ray.tnear[i] = 0;
      rh.ray.dir_x[i] = static_cast<float>(d.x());
      rh.ray.dir_y[i] = static_cast<float>(d.y());
      rh.ray.dir_z[i] = static_cast<float>(d.z());
      rh.ray.time[i] = 0;
      rh.ray.tfar[i] = kMiss;
      rh.ray.mask[i] = ~0u;
      rh.ray.id[i] = static_cast<unsigned>(i);
      rh.ray.flags[i] = 0;
      rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, scene, &context, &rh);
    for (int i = 0; i < n; ++i)
      hits[c0 + i] = rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID
                         ? Hit{}
                         : Hit{rh.ray.tfar[i], rh.hit.geomID[i]};
  }
}

struct Item {
  int station, row0, row1;
};

// The points of one item: coordinates and leaf labels.
struct Chunk {
  std::vector<float> xyz;
  std::vector<std::uint8_t> leaf;
};

struct Worker {
  RTCScene scene;
  const std::vector<Grid>& grids;
  const std::vector<Item>& items;
  const ScanOptions& o;
  std::vector<Chunk>& out;
  std::atomic<std::size_t>& next;
  std::atomic<std::uint64_t>& points;
  std::atomic<std::uint64_t>& rays;
  std::atomic<bool>& stop;

  void run() {
    std::vector<Hit> t;
    std::uint64_t traced = 0;
    for (std::size_t k; !stop.load(std::memory_order_relaxed) && (k = next++) < items.size();) {
      const Item& it = items[k];
      const Grid& g = grids[it.station];
      const int halo = o.mixed_pixels ? 1 : 0;
      const int first = std::max(0, it.row0 - halo), last = std::min(g.rows, it.row1 + halo);
      const std::size_t cols = static_cast<std::size_t>(g.cols);
      t.assign(static_cast<std::size_t>(last - first) * cols, Hit{});
      for (int r = first; r < last; ++r)
        trace_row(scene, g, r, t.data() + static_cast<std::size_t>(r - first) * cols);
      traced += static_cast<std::uint64_t>(last - first) * cols;
      std::vector<float>& xyz = out[k].xyz;
      for (int r = it.row0; r < it.row1; ++r)
        for (int c = 0; c < g.cols; ++c) {
          auto at = [&](int rr, int cc) -> const Hit& {
            return t[static_cast<std::size_t>(rr - first) * cols + static_cast<std::size_t>(cc)];
          };
          const float hit = at(r, c).range;
          if (hit == kMiss) continue;
          const std::uint64_t ray =
              static_cast<std::uint64_t>(r) * cols + static_cast<std::uint64_t>(c);
          const CounterStream random(o.seed, static_cast<std::uint64_t>(it.station), ray);
          if (o.dropout > 0 && random.uniform(kDropout) < o.dropout) continue;
          double range = hit;
          if (o.mixed_pixels) {
            double far = range;
            auto consider = [&](int rr, int cc) {
              if (rr < first || rr >= last || cc < 0 || cc >= g.cols) return;
              const float n = at(rr, cc).range;
              if (n != kMiss && n > hit * (1 + kMixedPixelJump)) far = std::max(far, double{n});
            };
            consider(r - 1, c);
            consider(r + 1, c);
            consider(r, c - 1);
            consider(r, c + 1);
            range += random.uniform(kMixed) * (far - range);
          }
          if (o.noise_sigma > 0) range += o.noise_sigma * random.gaussian(kNoise);
          const Vector3d p = g.origin + range * g.direction(r, c);
          xyz.push_back(static_cast<float>(p.x()));
          xyz.push_back(static_cast<float>(p.y()));
          xyz.push_back(static_cast<float>(p.z()));
          out[k].leaf.push_back(at(r, c).part == kLeaves ? 1 : 0);
        }
      const std::uint64_t total = points += xyz.size() / 3;
      if (total > o.max_points) stop = true;
    }
    rays += traced;
  }
};

// The chunks' points appended to the cloud in item order, each chunk freed once copied.
void gather(std::vector<Chunk>& out, const std::vector<Item>& items, std::uint64_t points,
            Cloud& cloud) {
  cloud.xyz.reserve(3 * points);
  cloud.station.reserve(points);
  cloud.leaf.reserve(points);
  for (std::size_t k = 0; k < items.size(); ++k) {
    cloud.xyz.insert(cloud.xyz.end(), out[k].xyz.begin(), out[k].xyz.end());
    cloud.station.insert(cloud.station.end(), out[k].leaf.size(),
                         static_cast<std::uint32_t>(items[k].station));
    cloud.leaf.insert(cloud.leaf.end(), out[k].leaf.begin(), out[k].leaf.end());
    out[k] = Chunk{};
  }
}

}  // namespace

std::vector<Vector3d> station_positions(const mesh::Mesh& m, const ScanOptions& o) {
  check(o);
  return stations_for(mesh_bounds(m, {}), o);
}

std::uint64_t default_max_points() {
  // Half the memory at 32 bytes a point: its coordinates and leaf label while tracing and in
  // the cloud, its station, and the writer's copy.
  return core::items_in_memory(2, 32);
}

Cloud scan(const mesh::Mesh& m, const ScanOptions& o) {
  return scan(m, mesh::Mesh{}, o);
}

Cloud scan(const mesh::Mesh& wood, const mesh::Mesh& leaves, const ScanOptions& given) {
  check(given);
  ScanOptions o = given;
  if (o.max_points == 0) o.max_points = default_max_points();
  const Bounds b = mesh_bounds(wood, leaves);
  Cloud cloud;
  cloud.origins = stations_for(b, o);
  const double step = o.angular_step_deg * std::numbers::pi / 180;
  std::vector<Grid> grids;
  std::vector<Item> items;
  for (int s = 0; s < o.stations; ++s) {
    grids.push_back(grid_for(cloud.origins[s], b, step));
    for (int r = 0; r < grids.back().rows; r += kChunkRows)
      items.push_back({s, r, std::min(r + kChunkRows, grids.back().rows)});
  }

  DevicePtr device(rtcNewDevice(nullptr));
  if (!device) check_device(nullptr, "create a device");
  if (!device) throw ScanError("scan: Embree failed to create a device");
  ScenePtr scene = build_scene(device.get(), wood, leaves);

  unsigned threads = o.threads > 0 ? o.threads : std::thread::hardware_concurrency();
  threads = std::clamp<unsigned>(threads, 1,
                                 static_cast<unsigned>(std::max<std::size_t>(1, items.size())));
  std::vector<Chunk> out(items.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::uint64_t> points{0}, rays{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto t0 = std::chrono::steady_clock::now();
  {
    std::vector<std::jthread> pool;
    for (unsigned i = 0; i < threads; ++i)
      pool.emplace_back([&] {
        try {
          Worker{scene.get(), grids, items, o, out, next, points, rays, stop}.run();
        } catch (...) {
          const std::lock_guard lock(error_mutex);
          if (!error) error = std::current_exception();
          stop = true;
        }
      });
  }
  cloud.stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  cloud.stats.rays = rays;
  cloud.stats.threads = threads;
  if (error) std::rethrow_exception(error);
  if (points > o.max_points)
    throw ScanError(
        fmt::format("scan: the cloud would have more than {} points (raise it with "
                    "--max-points, or make --angular-step larger)",
                    o.max_points));

  gather(out, items, points, cloud);
  return cloud;
}

}  // namespace lsys::scan
