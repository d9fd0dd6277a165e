// cpfg_conformance DIR: every cpfg file (.l) under DIR derived for steps 0-6, each string
// compared with the one cpfg derived (DIR/.../cpfg-strings/<name>/s<k>.str, and h<k>.str for
// the string after the homomorphism), module by module, parameters equal to 1e-4 relative
// (1e-5 absolute); one table row per file, then the totals. cpfg's strings are one character
// per module, so lsys's multi-character names (@Gs, ?P) are compared character by character.
// cpfg's -homo exits at a '?' without parameters where its homomorphism applies (it takes it
// for a sub-L-system's start and finds none): its string then ends with that '?', and the
// homomorphism's string is counted equal up to there, apart from the exact ones.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "lsys/compiler/compile.hpp"
#include "lsys/grow/grow.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int kSteps = 6;
// A derivation past this many modules is not compared (cpfg's strings over 400 KB were not
// kept either).
constexpr std::uint64_t kMaxModules = 20'000'000;

struct Module {
  char symbol;
  std::vector<double> params;
};

std::string show(const Module& m) {
  std::string s(1, m.symbol);
  if (m.params.empty()) return s;
  s += '(';
  for (std::size_t i = 0; i < m.params.size(); ++i)
    s += fmt::format("{}{:g}", i ? "," : "", m.params[i]);
  return s + ')';
}

// cpfg's text: one character per module, then its parameters in parentheses; blanks and line
// breaks mean nothing.
std::optional<std::vector<Module>> parse_cpfg(const std::string& text) {
  std::vector<Module> out;
  std::size_t i = 0;
  const auto skip = [&] {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  };
  for (skip(); i < text.size(); skip()) {
    Module m{text[i++], {}};
    skip();
    if (i < text.size() && text[i] == '(') {
      ++i;
      for (;;) {
        skip();
        char* end = nullptr;
        const double v = std::strtod(text.c_str() + i, &end);
        if (end == text.c_str() + i) return std::nullopt;
        m.params.push_back(v);
        i = static_cast<std::size_t>(end - text.c_str());
        skip();
        if (i < text.size() && text[i] == ',') {
          ++i;
          continue;
        }
        if (i < text.size() && text[i] == ')') {
          ++i;
          break;
        }
        return std::nullopt;
      }
    }
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<Module> ours(const lsys::ir::Program& p, const lsys::derive::String& s) {
  std::vector<Module> out;
  s.for_each(p, [&](lsys::ir::SymbolId id, const double* params) {
    const lsys::ir::Symbol& sym = p.symbols[id];
    for (char c : sym.name) out.push_back(Module{c, {}});
    out.back().params.assign(params, params + sym.arity);
  });
  return out;
}

bool same(double a, double b) {
  return std::fabs(a - b) <= 1e-5 + 1e-4 * std::fabs(b);
}

// The first difference, or empty when the strings are equal.
std::string difference(const std::vector<Module>& a, const std::vector<Module>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    bool equal = a[i].symbol == b[i].symbol && a[i].params.size() == b[i].params.size();
    for (std::size_t k = 0; equal && k < a[i].params.size(); ++k)
      equal = same(a[i].params[k], b[i].params[k]);
    if (!equal) return fmt::format("module {}: {} (cpfg {})", i, show(a[i]), show(b[i]));
  }
  if (a.size() != b.size()) return fmt::format("{} modules (cpfg {})", a.size(), b.size());
  return {};
}

std::optional<std::string> read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Whether `want` is cpfg's -homo string cut where cpfg exits at a '?' of `got`: the same
// modules up to a last '?' without parameters.
bool cut_at_query(const std::vector<Module>& got, const std::vector<Module>& want) {
  if (want.empty() || want.back().symbol != '?' || !want.back().params.empty() ||
      got.size() < want.size())
    return false;
  const std::vector<Module> head(got.begin(),
                                 got.begin() + static_cast<std::ptrdiff_t>(want.size()));
  return difference(head, want).empty();
}

struct Row {
  std::string file;
  bool accepted = false;
  int equal = 0, compared = 0;
  int cut = 0;       // homomorphism strings equal up to where cpfg exits
  std::string note;  // why it was refused, or its first difference
};

Row run(const fs::path& file, const fs::path& reference) {
  Row row;
  row.file = fs::relative(file).string();
  lsys::CompileOptions o;
  o.dialect = lsys::Dialect::Cpfg;
  lsys::Compilation c = lsys::compile_file(file.string(), o);
  if (!c.program) {
    const auto& all = c.diagnostics.all();
    const auto e = std::find_if(all.begin(), all.end(),
                                [](const auto& d) { return d.severity == lsys::Severity::Error; });
    row.note = e == all.end() ? c.unreadable
                              : fmt::format("{}:{}: {}", e->span.line, e->span.column, e->message);
    return row;
  }
  row.accepted = true;
  const lsys::ir::Program& p = *c.program;
  for (int k = 0; k <= kSteps; ++k) {
    for (const char* kind : {"s", "h"}) {
      const std::optional<std::string> text = read(reference / fmt::format("{}{}.str", kind, k));
      if (!text) continue;
      ++row.compared;
      std::optional<std::vector<Module>> want = parse_cpfg(*text);
      std::string diff;
      try {
        lsys::grow::Options g;
        g.derive.steps = static_cast<std::uint32_t>(k);
        g.derive.seed = p.seed;
        g.derive.max_modules = kMaxModules;
        lsys::derive::Result r = lsys::grow::derive(p, g);
        std::vector<Module> got = *kind == 'h'
                                      ? ours(p, lsys::derive::interpret(p, r.string, g.derive))
                                      : ours(p, r.string);
        diff = want ? difference(got, *want) : "cpfg's string does not parse";
        if (!diff.empty() && *kind == 'h' && want && cut_at_query(got, *want)) {
          ++row.cut;
          diff.clear();
          if (row.note.empty())
            row.note = fmt::format("h{}: equal up to the '?' where cpfg exits (module {})", k,
                                   want->size() - 1);
        }
      } catch (const std::exception& e) {
        diff = e.what();
      }
      if (diff.empty()) {
        ++row.equal;
      } else if (row.note.empty()) {
        row.note = fmt::format("{}{}: {}", kind, k, diff);
      }
    }
  }
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: cpfg_conformance DIR\n";
    return 2;
  }
  std::vector<fs::path> files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(argv[1], ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file() && it->path().extension() == ".l") files.push_back(it->path());
  if (ec) {
    std::cerr << fmt::format("cpfg_conformance: {}: {}\n", argv[1], ec.message());
    return 74;
  }
  std::sort(files.begin(), files.end());
  int total = 0, accepted = 0, all_equal = 0, all_cut = 0;
  std::cout << fmt::format("{:<64} {:>8} {:>7}  {}\n", "file", "accepted", "equal",
                           "first difference / why refused");
  for (const fs::path& f : files) {
    const fs::path reference = f.parent_path() / "cpfg-strings" / f.stem();
    if (!fs::is_directory(reference)) continue;  // not an L-system cpfg derived (a panel)
    Row row = run(f, reference);
    ++total;
    accepted += row.accepted ? 1 : 0;
    const bool every = row.accepted && row.equal == row.compared;
    all_equal += every && row.cut == 0 ? 1 : 0;
    all_cut += every && row.cut > 0 ? 1 : 0;
    std::cout << fmt::format("{:<64} {:>8} {:>7}  {}\n", row.file, row.accepted ? "yes" : "no",
                             row.accepted ? fmt::format("{}/{}", row.equal, row.compared) : "-",
                             row.note.substr(0, 160));
  }
  std::cout << fmt::format(
      "\n{} files: {} accepted ({:.0f}%), {} equal at every step ({:.0f}%), {} more equal up to "
      "where cpfg's -homo exits\n",
      total, accepted, total ? 100.0 * accepted / total : 0, all_equal,
      total ? 100.0 * all_equal / total : 0, all_cut);
  return 0;
}
