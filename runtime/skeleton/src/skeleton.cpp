// Skeleton CSV reading and writing, and the structural helpers (children, forks, length,
// resampling).
#include "lsys/skeleton/skeleton.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <string_view>
#include <unordered_map>

#include <fmt/format.h>

#include "lsys/core/files.hpp"

namespace lsys::skeleton {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

// Where each node came from, for messages: a file line, or an index in memory.
struct Origin {
  const std::string* path = nullptr;                // null for a skeleton built in memory
  const std::vector<std::size_t>* lines = nullptr;  // line of each node when reading a file

  [[noreturn]] void fail(std::size_t node, const std::string& what) const {
    if (path != nullptr) throw SkeletonError(fmt::format("{}:{}: {}", *path, (*lines)[node], what));
    throw SkeletonError(fmt::format("skeleton node {}: {}", node, what));
  }
};

std::vector<std::ptrdiff_t> link(const core::Skeleton& s, const Origin& origin) {
  std::unordered_map<std::int64_t, std::size_t> index;
  index.reserve(s.nodes.size());
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    auto [it, fresh] = index.emplace(s.nodes[i].id, i);
    if (!fresh) {
      origin.fail(i, fmt::format("duplicate node id {} (first used by node {})", s.nodes[i].id,
                                 s.nodes[it->second].id));
    }
  }
  std::vector<std::ptrdiff_t> parent(s.nodes.size(), -1);
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    if (s.nodes[i].parent == -1) continue;
    auto it = index.find(s.nodes[i].parent);
    if (it == index.end()) {
      origin.fail(i, fmt::format("node {} has parent {}, which does not exist", s.nodes[i].id,
                                 s.nodes[i].parent));
    }
    parent[i] = static_cast<std::ptrdiff_t>(it->second);
  }
  // Cycles: walk up from every node; 1 = on the current walk, 2 = known to reach a root.
  std::vector<unsigned char> state(s.nodes.size(), 0);
  std::vector<std::size_t> walk;
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    walk.clear();
    std::ptrdiff_t j = static_cast<std::ptrdiff_t>(i);
    while (j >= 0 && state[static_cast<std::size_t>(j)] == 0) {
      state[static_cast<std::size_t>(j)] = 1;
      walk.push_back(static_cast<std::size_t>(j));
      j = parent[static_cast<std::size_t>(j)];
    }
    if (j >= 0 && state[static_cast<std::size_t>(j)] == 1) {
      std::size_t k = static_cast<std::size_t>(j);
      origin.fail(k, fmt::format("node {} is its own ancestor (a cycle)", s.nodes[k].id));
    }
    for (std::size_t k : walk) state[k] = 2;
  }
  return parent;
}

}  // namespace

core::Skeleton read_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SkeletonError(fmt::format("{}: cannot open", path));
  auto fail = [&](std::size_t line, const std::string& what) -> void {
    throw SkeletonError(fmt::format("{}:{}: {}", path, line, what));
  };
  std::string text;
  std::size_t line_no = 0;
  bool header = false;
  core::Skeleton s;
  std::vector<std::size_t> lines;
  while (std::getline(in, text)) {
    ++line_no;
    std::string_view line = trim(text);
    if (!header) {
      std::vector<std::string_view> f = split(line);
      bool ok = f.size() == 6 && f[0] == "node_id" &&
                (f[1] == "parent_id" || f[1] == "parent_node_id") && f[2] == "x" && f[3] == "y" &&
                f[4] == "z" && f[5] == "radius";
      if (!ok) {
        fail(line_no, fmt::format("bad header {} (expected node_id,parent_id,x,y,z,radius)",
                                  core::quoted(line)));
      }
      header = true;
      continue;
    }
    if (line.empty()) continue;
    std::vector<std::string_view> f = split(line);
    if (f.size() != 6) fail(line_no, fmt::format("{} fields, expected 6", f.size()));
    auto integer = [&](std::string_view v, const char* name) {
      std::int64_t x = 0;
      auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
      if (v.empty() || ec != std::errc() || end != v.data() + v.size()) {
        fail(line_no, fmt::format("{} {} is not an integer", name, core::quoted(v)));
      }
      return x;
    };
    auto real = [&](std::string_view v, const char* name) {
      double x = 0;
      auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
      if (v.empty() || ec != std::errc() || end != v.data() + v.size()) {
        fail(line_no, fmt::format("{} {} is not a number", name, core::quoted(v)));
      }
      if (!std::isfinite(x))
        fail(line_no, fmt::format("{} {} is not finite", name, core::quoted(v)));
      return x;
    };
    core::SkeletonNode n;
    n.id = integer(f[0], "node_id");
    if (n.id < 0) fail(line_no, fmt::format("node_id {} is negative", n.id));
    n.parent = f[1].empty() ? -1 : integer(f[1], "parent_id");
    if (!f[1].empty() && n.parent < 0) {
      fail(line_no, fmt::format("parent_id {} is negative", n.parent));
    }
    n.position = {real(f[2], "x"), real(f[3], "y"), real(f[4], "z")};
    n.radius = real(f[5], "radius");
    if (n.radius < 0) fail(line_no, fmt::format("radius {} is negative", n.radius));
    s.nodes.push_back(n);
    lines.push_back(line_no);
  }
  if (in.bad()) throw SkeletonError(fmt::format("{}: read error", path));
  if (!header) fail(line_no + 1, "missing header (expected node_id,parent_id,x,y,z,radius)");
  link(s, Origin{&path, &lines});
  return s;
}

void write_csv(const core::Skeleton& s, const std::string& path) {
  parent_indices(s);  // refuse to write what could not be read back
  std::string buffer = "node_id,parent_id,x,y,z,radius\n";
  for (const core::SkeletonNode& n : s.nodes) {
    if (n.parent == -1) {
      fmt::format_to(std::back_inserter(buffer), "{},,{},{},{},{}\n", n.id, n.position.x(),
                     n.position.y(), n.position.z(), n.radius);
    } else {
      fmt::format_to(std::back_inserter(buffer), "{},{},{},{},{},{}\n", n.id, n.parent,
                     n.position.x(), n.position.y(), n.position.z(), n.radius);
    }
  }
  core::write_file_atomically(path, buffer);
}

std::vector<std::ptrdiff_t> parent_indices(const core::Skeleton& s) {
  return link(s, Origin{});
}

std::vector<std::vector<std::size_t>> children(const core::Skeleton& s) {
  std::vector<std::ptrdiff_t> parent = parent_indices(s);
  std::vector<std::vector<std::size_t>> c(s.nodes.size());
  for (std::size_t i = 0; i < parent.size(); ++i) {
    if (parent[i] >= 0) c[static_cast<std::size_t>(parent[i])].push_back(i);
  }
  return c;
}

std::vector<std::size_t> forks(const core::Skeleton& s) {
  std::vector<std::vector<std::size_t>> c = children(s);
  std::vector<std::size_t> f;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c[i].size() >= 2) f.push_back(i);
  }
  return f;
}

std::size_t fork_degree(const core::Skeleton& s, std::size_t index) {
  if (index >= s.nodes.size()) {
    throw SkeletonError(
        fmt::format("node index {} out of range ({} nodes)", index, s.nodes.size()));
  }
  std::int64_t id = s.nodes[index].id;
  return static_cast<std::size_t>(std::count_if(
      s.nodes.begin(), s.nodes.end(), [&](const core::SkeletonNode& n) { return n.parent == id; }));
}

double total_length(const core::Skeleton& s) {
  std::vector<std::ptrdiff_t> parent = parent_indices(s);
  double sum = 0;
  for (std::size_t i = 0; i < parent.size(); ++i) {
    if (parent[i] >= 0) {
      sum += (s.nodes[i].position - s.nodes[static_cast<std::size_t>(parent[i])].position).norm();
    }
  }
  return sum;
}

std::vector<Sample> resample(const core::Skeleton& s, double step, core::Radii radii) {
  if (!(step > 0) || !std::isfinite(step)) {
    throw SkeletonError(fmt::format("resampling step {} is not a positive number", step));
  }
  std::vector<std::ptrdiff_t> parent = parent_indices(s);
  std::vector<Sample> out;
  for (std::size_t i = 0; i < parent.size(); ++i) {
    if (parent[i] < 0) continue;
    const core::SkeletonNode& a = s.nodes[static_cast<std::size_t>(parent[i])];
    const core::SkeletonNode& b = s.nodes[i];
    double length = (b.position - a.position).norm();
    if (length == 0) continue;
    double pieces = std::max(1.0, std::ceil(length / step));
    auto n = static_cast<std::size_t>(pieces);
    for (std::size_t k = 0; k < n; ++k) {
      double t = (static_cast<double>(k) + 0.5) / pieces;
      out.push_back({a.position + t * (b.position - a.position), core::edge_radius(a, b, t, radii),
                     length / pieces, i});
    }
  }
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    out.push_back({s.nodes[i].position, s.nodes[i].radius, 0.0, i});
  }
  return out;
}

}  // namespace lsys::skeleton
