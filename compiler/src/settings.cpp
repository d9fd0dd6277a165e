// Pass "settings": the value of every statement that is not a production, in file order.
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "passes.hpp"

namespace lsys::passes {

namespace {

std::string_view section_name(ast::Section s) {
  switch (s) {
    case ast::Section::Productions: return "productions";
    case ast::Section::Interpretation: return "interpretation";
    case ast::Section::Decomposition: return "decomposition";
  }
  return "";
}

// A whole number in [lo, hi], or an error at the expression.
std::optional<double> whole(Context& ctx, const ast::Expr& e, std::string_view what, double lo,
                            double hi) {
  std::optional<double> v = fold(e, ctx, what);
  if (!v) return std::nullopt;
  if (!(*v >= lo && *v <= hi) || std::floor(*v) != *v) {
    ctx.diagnostics.error(
        e.span, fmt::format("{} must be a whole number from {} to {}, found {}", what, lo, hi, *v));
    return std::nullopt;
  }
  return v;
}

// What the pass has seen so far: where each once-only statement was, the -D overrides and
// which of them a define used, and the section it is in.
struct Seen {
  std::map<std::string, Span, std::less<>> define_at;
  std::map<std::string, double, std::less<>> overrides;  // the last -D of a name wins
  std::map<std::string, bool, std::less<>> used_override;
  const ast::Statement* lsystem_at = nullptr;
  const ast::Statement* length_at = nullptr;
  const ast::Statement* seed_at = nullptr;
  const ast::Statement* angle_at = nullptr;
  const ast::Statement* tropism_at = nullptr;
  ast::Section section = ast::Section::Productions;
  const ast::Statement* depth_at[3] = {nullptr, nullptr, nullptr};
  std::uint32_t context_line = 0;  // of the ignore: or consider: statement
  std::uint32_t lsystem = 0;       // 0, or 1 + the sub-L-system's index
};

// The sub-L-system the statements are in, or null in the first L-system.
SubLsystem* sub(Context& ctx, const Seen& seen) {
  return seen.lsystem == 0 ? nullptr : &ctx.sub_lsystems[seen.lsystem - 1];
}

// cpfg's id of an L-system: its name read as a number, as atof reads it.
double lsystem_number(const std::string& name) {
  return std::strtod(name.c_str(), nullptr);
}

// Whether `st` is the first statement of its kind; an error at it when it is not.
bool once(Context& ctx, const ast::Statement*& seen, const ast::Statement& st,
          std::string_view what) {
  if (seen)
    ctx.diagnostics.error(st.span,
                          fmt::format("duplicate '{}' (first at line {})", what, seen->span.line));
  else
    seen = &st;
  return seen == &st;
}

// `define name = { e, ... }`: a table, whose entries must all fold; -D cannot set it.
void define_table(Context& ctx, const Seen& seen, const ast::Define& s) {
  std::vector<double> values;
  bool ok = true;
  for (const ast::Expr& e : s.values) {
    std::optional<double> v = fold(e, ctx, "a define");
    ok = ok && v.has_value();
    values.push_back(v.value_or(0));
  }
  if (seen.overrides.count(s.name) != 0)
    ctx.diagnostics.error(s.name_span,
                          fmt::format("'{}' is a table and cannot be set with -D", s.name));
  if (!ok) return;
  ctx.tables.emplace(s.name, static_cast<std::uint32_t>(ctx.table_values.size()));
  ctx.table_values.push_back(std::move(values));
  ctx.table_names.push_back(s.name);
}

// The statements that set nothing here (module declarations, includes, the end line).
template <typename Statement>
void setting(Context&, Seen&, const ast::Statement&, const Statement&) {}

void setting(Context& ctx, Seen& seen, const ast::Statement& st, const ast::LsystemName& s) {
  if (s.sub) {
    SubLsystem l;
    l.number = lsystem_number(s.name);
    l.at = st.span;
    l.ring = s.ring;
    ctx.sub_lsystems.push_back(l);
    const auto lsystem_at = seen.lsystem_at;
    seen = Seen{seen.define_at, seen.overrides, seen.used_override};
    seen.lsystem_at = lsystem_at;
    seen.lsystem = static_cast<std::uint32_t>(ctx.sub_lsystems.size());
    return;
  }
  if (!once(ctx, seen.lsystem_at, st, "lsystem:")) return;
  ctx.name = s.name;
  ctx.number = lsystem_number(s.name);
}

void setting(Context& ctx, Seen& seen, const ast::Statement&, const ast::Define& s) {
  if (auto it = seen.define_at.find(s.name); it != seen.define_at.end()) {
    ctx.diagnostics.error(s.name_span, fmt::format("duplicate define '{}' (first "
                                                   "defined at line {})",
                                                   s.name, it->second.line));
    return;
  }
  if (find_function(s.name) || s.name == "pi" || s.name == "rand" || s.name == "nrand") {
    ctx.diagnostics.error(s.name_span,
                          fmt::format("'{}' is a built-in name and cannot be defined", s.name));
    return;
  }
  seen.define_at.emplace(s.name, s.name_span);
  if (s.is_table) {
    define_table(ctx, seen, s);
    return;
  }
  std::optional<double> v = fold(s.values.front(), ctx, "a define");
  if (auto o = seen.overrides.find(s.name); o != seen.overrides.end()) {
    v = o->second;
    seen.used_override[s.name] = true;
  }
  if (v) ctx.defines.emplace(s.name, *v);
}

void setting(Context& ctx, Seen& seen, const ast::Statement& st, const ast::DerivationLength& s) {
  if (sub(ctx, seen)) return;  // cpfg derives every L-system by the first one's length
  if (!once(ctx, seen.length_at, st, "derivation length:")) return;
  if (auto v = whole(ctx, s.value, "the derivation length", 0, 1e9))
    ctx.derivation_length = static_cast<std::uint32_t>(*v);
}

void setting(Context& ctx, Seen& seen, const ast::Statement& st, const ast::Axiom& s) {
  if (sub(ctx, seen)) return;  // a sub-L-system's axiom is never used
  if (ctx.axiom) {
    ctx.diagnostics.error(
        st.span, fmt::format("duplicate 'axiom:' (first at line {})", ctx.axiom_span.line));
    return;
  }
  ctx.axiom = &s;
  ctx.axiom_span = st.span;
}

void setting(Context& ctx, Seen& seen, const ast::Statement& st, const ast::Seed& s) {
  SubLsystem* l = sub(ctx, seen);
  if (seen.section == ast::Section::Interpretation) {  // cpfg's homomorphism's own seed
    if (auto v = whole(ctx, s.value, "the homomorphism's seed", 0, 4294967295.0))
      (l ? l->homomorphism_seed : ctx.homomorphism_seed) = static_cast<std::uint64_t>(*v);
    return;
  }
  (l ? l->stochastic : ctx.stochastic) = true;
  if (l) return;  // the first L-system's seed counts alone
  if (!once(ctx, seen.seed_at, st, "seed:")) return;
  if (auto v = whole(ctx, s.value, "the seed", 0, 9007199254740992.0))
    ctx.seed = static_cast<std::uint64_t>(*v);
}

void setting(Context& ctx, Seen& seen, const ast::Statement& st, const ast::Angle& s) {
  if (!once(ctx, seen.angle_at, st, "angle:")) return;
  if (auto v = fold(s.value, ctx, "the angle")) ctx.angle = *v;
}

// `ignore:` or `consider:`, at most one of them, once.
void setting(Context& ctx, Seen& seen, const ast::Statement& st, const ast::SymbolList& s) {
  const ast::SymbolList*& list = sub(ctx, seen) ? sub(ctx, seen)->context_list : ctx.context_list;
  if (list && list->consider == s.consider) {
    ctx.diagnostics.error(st.span,
                          fmt::format("duplicate '{}' (first at line {})",
                                      s.consider ? "consider:" : "ignore:", seen.context_line));
    return;
  }
  if (list) {
    ctx.diagnostics.error(st.span,
                          fmt::format("'{}' cannot be used with '{}' (line {}): a file "
                                      "has at most one of the two",
                                      s.consider ? "consider:" : "ignore:",
                                      list->consider ? "consider:" : "ignore:", seen.context_line));
    return;
  }
  list = &s;
  seen.context_line = st.span.line;
}

void setting(Context&, Seen& seen, const ast::Statement&, const ast::SectionStart& s) {
  seen.section = s.section;
}

// `maximum depth:`, once in each of the interpretation and decomposition sections.
void setting(Context& ctx, Seen& seen, const ast::Statement& st, const ast::MaximumDepth& s) {
  if (seen.section == ast::Section::Productions) {
    ctx.diagnostics.error(st.span,
                          "'maximum depth:' belongs in an 'interpretation:' or "
                          "'decomposition:' section");
    return;
  }
  std::size_t k = static_cast<std::size_t>(seen.section);
  if (seen.depth_at[k]) {
    ctx.diagnostics.error(st.span,
                          fmt::format("duplicate 'maximum depth:' in the {} "
                                      "section (first at line {})",
                                      section_name(seen.section), seen.depth_at[k]->span.line));
    return;
  }
  seen.depth_at[k] = &st;
  if (auto v = whole(ctx, s.value, "the maximum depth", 1, 1e6)) {
    auto depth = static_cast<std::uint32_t>(*v);
    SubLsystem* l = sub(ctx, seen);
    const bool homomorphism = seen.section == ast::Section::Interpretation;
    (homomorphism ? (l ? l->depth_interpretation : ctx.depth_interpretation)
                  : (l ? l->depth_decomposition : ctx.depth_decomposition)) = depth;
  }
}

void setting(Context& ctx, Seen& seen, const ast::Statement& st, const ast::Tropism& s) {
  if (!once(ctx, seen.tropism_at, st, "tropism:")) return;
  std::optional<double> v[4] = {fold(s.x, ctx, "tropism"), fold(s.y, ctx, "tropism"),
                                fold(s.z, ctx, "tropism"), fold(s.e, ctx, "tropism")};
  if (v[0] && v[1] && v[2] && v[3]) {
    if (*v[0] == 0 && *v[1] == 0 && *v[2] == 0) {
      ctx.diagnostics.error(s.x.span, "the tropism vector must not be zero");
      return;
    }
    ctx.tropism = std::array<double, 4>{*v[0], *v[1], *v[2], *v[3]};
  }
}

void setting(Context& ctx, Seen& seen, const ast::Statement& st, const ast::Production& s) {
  ctx.productions.push_back({&s, seen.section, st.span, seen.lsystem});
}

}  // namespace

void settings(Context& ctx) {
  Seen seen;
  for (const auto& [name, value] : ctx.options.defines) seen.overrides[name] = value;
  for (const ast::Statement* stp : ctx.statements) {
    const ast::Statement& st = *stp;
    std::visit([&](const auto& s) { setting(ctx, seen, st, s); }, st.body);
  }
  if (!ctx.axiom && !ctx.syntax_errors)
    ctx.diagnostics.error(Span{0, 1, 1, 0}, "the file has no 'axiom:'");
  if (ctx.options.derivation_length) ctx.derivation_length = *ctx.options.derivation_length;
  if (ctx.options.seed) ctx.seed = *ctx.options.seed;
  for (const auto& [name, value] : ctx.options.defines)
    if (!seen.used_override[name] && ctx.tables.count(name) == 0)
      ctx.unknown_defines.push_back(name);
}

}  // namespace lsys::passes
