// Where the DBH is taken: stems sampled as rings of points whose diameters are known at every
// height: a tapering stem with a buttress, one whose radius steps down (no buttress), and one
// with a collar at breast height.
#include <cmath>
#include <functional>
#include <random>

#include <doctest/doctest.h>

#include "lsys/extractor/measure.hpp"
#include "trees.hpp"

using namespace lsys;
using namespace lsys::extract;
using namespace lsys::test;

namespace {

constexpr double kTall = 6;  // the stems' height

// The stem's radius at height z toward angle phi.
using Surface = std::function<double(double z, double phi)>;

struct Scanned {
  Tree tree;
  core::PointCloud cloud;
};

// A vertical stem, a node every 0.1 with the surface's mean radius there, its surface a ring
// of 360 points every 2 cm of height; with `noise`, each point moved by up to that much along
// x, y and z (uniformly, fixed seed), and only the half toward +x seen, as from one station.
Scanned stem(const Surface& r, double noise = 0) {
  Scanned s;
  auto mean = [&](double z) {
    double sum = 0;
    for (int a = 0; a < 360; ++a) sum += r(z, a * M_PI / 180);
    return sum / 360;
  };
  s.tree.skeleton.push_back(SkeletonNode{0, -1, {0, 0, 0}, mean(0)});
  std::size_t k = 0;
  for (int i = 1; i <= 60; ++i) k = add(s.tree, k, {0, 0, 0.1 * i}, mean(0.1 * i));
  build_topology(s.tree);
  std::mt19937 random(7);
  auto jitter = [&] { return noise * (2 * static_cast<double>(random()) / random.max() - 1); };
  for (int i = 0; i < 300; ++i) {
    const double z = 0.01 + 0.02 * i;
    for (int a = 0; a < 360; ++a) {
      const double phi = a * M_PI / 180, radius = r(z, phi);
      if (noise > 0 && std::cos(phi) < 0) continue;
      s.cloud.points.emplace_back(float(radius * std::cos(phi) + jitter()),
                                  float(radius * std::sin(phi) + jitter()), float(z + jitter()));
    }
  }
  for (std::uint32_t i = 0; i < s.cloud.points.size(); ++i) s.tree.points.push_back(i);
  return s;
}

double taper(double z) {
  return 0.2 - 0.01 * z;
}

// Four flanges from the foot, as wide as the stem at the foot and fading out at 2.42.
double buttressed(double z, double phi) {
  const double flange = z < 2.42 ? 2 * std::pow(1 - z / 2.42, 2) : 0.0;
  return taper(z) * (1 + flange * std::pow(std::max(0.0, std::cos(2 * phi)), 4));
}

}  // namespace

TEST_CASE("dbh: half a metre above the top of a buttress") {
  const Scanned s = stem(buttressed);
  const Measurements m = measure(s.tree, s.cloud);
  REQUIRE(m.buttress.has_value());
  // The circle fits the stem between the flanges. A slice is irregular while more than 20% of
  // its points lie beyond 1.2 times the circle's radius: f cos⁴(2 phi) > 0.2 on a share
  // acos((0.2 / f)^¼) / pi of the angles, over 0.2 while f > 0.467, below z = 1.25. So the
  // slice at 1.2 is the buttress's top and the DBH is taken at 1.7, where the circle is the
  // stem's between flanges 20% of its radius high.
  CHECK(*m.buttress == doctest::Approx(1.2));
  CHECK(m.dbh_height == doctest::Approx(1.7));
  REQUIRE(m.dbh.has_value());
  CHECK(*m.dbh == doctest::Approx(2 * taper(1.7)).epsilon(0.01));
  const nlohmann::ordered_json j = to_json(m);
  CHECK(j["dbh"]["buttress"].get<double>() == doctest::Approx(*m.buttress));
  CHECK(j["dbh"]["height"].get<double>() == doctest::Approx(m.dbh_height));
}

TEST_CASE("dbh: a buttress seen from one side through 5 mm of noise") {
  const Scanned s = stem(buttressed, 0.005);
  const Measurements m = measure(s.tree, s.cloud);
  REQUIRE(m.buttress.has_value());
  CHECK(*m.buttress > 1.0);
  CHECK(*m.buttress < 1.4);
  CHECK(m.dbh_height == doctest::Approx(*m.buttress + 0.5));
  REQUIRE(m.dbh.has_value());
  CHECK(*m.dbh == doctest::Approx(2 * taper(m.dbh_height)).epsilon(0.03));
}

TEST_CASE("dbh: a stem whose radius steps down at 2.5 has no buttress") {
  const Scanned s = stem([](double z, double) { return z < 2.5 ? 0.2 : 0.15; });
  const Measurements m = measure(s.tree, s.cloud);
  CHECK_FALSE(m.buttress.has_value());
  CHECK(m.dbh_height == doctest::Approx(1.3));
  REQUIRE(m.dbh.has_value());
  CHECK(*m.dbh == doctest::Approx(0.4).epsilon(1e-4));
}

TEST_CASE("dbh: a collar at breast height moves the measurement up past it") {
  // 30% wider from 1.2 to 1.4, which the slices at 1.2, 1.3 and 1.4 hold.
  const Scanned s =
      stem([](double z, double) { return taper(z) * (std::abs(z - 1.3) < 0.1 ? 1.3 : 1.0); });
  const Measurements m = measure(s.tree, s.cloud);
  CHECK_FALSE(m.buttress.has_value());
  CHECK(m.dbh_height == doctest::Approx(1.5));
  REQUIRE(m.dbh.has_value());
  CHECK(*m.dbh == doctest::Approx(2 * taper(1.5)).epsilon(0.01));
}
