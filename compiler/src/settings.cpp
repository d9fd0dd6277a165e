// Pass "settings": the value of every statement that is not a production, in file order.
#include <cmath>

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

}  // namespace

void settings(Context& ctx) {
  std::map<std::string, Span, std::less<>> define_at;
  std::map<std::string, double, std::less<>> overrides;  // the last -D of a name wins
  for (const auto& [name, value] : ctx.options.defines) overrides[name] = value;
  std::map<std::string, bool, std::less<>> used_override;
  const ast::Statement* lsystem_at = nullptr;
  const ast::Statement* length_at = nullptr;
  const ast::Statement* seed_at = nullptr;
  const ast::Statement* angle_at = nullptr;
  const ast::Statement* tropism_at = nullptr;
  ast::Section section = ast::Section::Productions;
  const ast::Statement* depth_at[3] = {nullptr, nullptr, nullptr};

  auto once = [&](const ast::Statement*& seen, const ast::Statement& st, std::string_view what) {
    if (seen)
      ctx.diagnostics.error(
          st.span, fmt::format("duplicate '{}' (first at line {})", what, seen->span.line));
    else
      seen = &st;
    return seen == &st;
  };

  std::uint32_t context_line = 0;  // of the ignore: or consider: statement
  for (const ast::Statement* stp : ctx.statements) {
    const ast::Statement& st = *stp;
    std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, ast::LsystemName>) {
            if (once(lsystem_at, st, "lsystem:")) ctx.name = s.name;
          } else if constexpr (std::is_same_v<T, ast::Define>) {
            if (auto it = define_at.find(s.name); it != define_at.end()) {
              ctx.diagnostics.error(s.name_span, fmt::format("duplicate define '{}' (first "
                                                             "defined at line {})",
                                                             s.name, it->second.line));
              return;
            }
            if (find_function(s.name) || s.name == "pi" || s.name == "rand" || s.name == "nrand") {
              ctx.diagnostics.error(
                  s.name_span,
                  fmt::format("'{}' is a built-in name and cannot be defined", s.name));
              return;
            }
            define_at.emplace(s.name, s.name_span);
            if (s.is_table) {
              std::vector<double> values;
              bool ok = true;
              for (const ast::Expr& e : s.values) {
                std::optional<double> v = fold(e, ctx, "a define");
                ok = ok && v.has_value();
                values.push_back(v.value_or(0));
              }
              if (overrides.count(s.name) != 0)
                ctx.diagnostics.error(
                    s.name_span, fmt::format("'{}' is a table and cannot be set with -D", s.name));
              if (!ok) return;
              ctx.tables.emplace(s.name, static_cast<std::uint32_t>(ctx.table_values.size()));
              ctx.table_values.push_back(std::move(values));
              ctx.table_names.push_back(s.name);
            } else {
              std::optional<double> v = fold(s.values.front(), ctx, "a define");
              if (auto o = overrides.find(s.name); o != overrides.end()) {
                v = o->second;
                used_override[s.name] = true;
              }
              if (v) ctx.defines.emplace(s.name, *v);
            }
          } else if constexpr (std::is_same_v<T, ast::DerivationLength>) {
            if (!once(length_at, st, "derivation length:")) return;
            if (auto v = whole(ctx, s.value, "the derivation length", 0, 1e9))
              ctx.derivation_length = static_cast<std::uint32_t>(*v);
          } else if constexpr (std::is_same_v<T, ast::Axiom>) {
            if (ctx.axiom) {
              ctx.diagnostics.error(st.span, fmt::format("duplicate 'axiom:' (first at line {})",
                                                         ctx.axiom_span.line));
              return;
            }
            ctx.axiom = &s;
            ctx.axiom_span = st.span;
          } else if constexpr (std::is_same_v<T, ast::Seed>) {
            if (!once(seed_at, st, "seed:")) return;
            if (auto v = whole(ctx, s.value, "the seed", 0, 9007199254740992.0))
              ctx.seed = static_cast<std::uint64_t>(*v);
          } else if constexpr (std::is_same_v<T, ast::Angle>) {
            if (!once(angle_at, st, "angle:")) return;
            if (auto v = fold(s.value, ctx, "the angle")) ctx.angle = *v;
          } else if constexpr (std::is_same_v<T, ast::SymbolList>) {
            if (ctx.context_list && ctx.context_list->consider == s.consider) {
              ctx.diagnostics.error(st.span,
                                    fmt::format("duplicate '{}' (first at line {})",
                                                s.consider ? "consider:" : "ignore:",
                                                context_line));
              return;
            }
            if (ctx.context_list) {
              ctx.diagnostics.error(
                  st.span, fmt::format("'{}' cannot be used with '{}' (line {}): a file has at "
                                       "most one of the two",
                                       s.consider ? "consider:" : "ignore:",
                                       ctx.context_list->consider ? "consider:" : "ignore:",
                                       context_line));
              return;
            }
            ctx.context_list = &s;
            context_line = st.span.line;
          } else if constexpr (std::is_same_v<T, ast::SectionStart>) {
            section = s.section;
          } else if constexpr (std::is_same_v<T, ast::MaximumDepth>) {
            if (section == ast::Section::Productions) {
              ctx.diagnostics.error(st.span,
                                    "'maximum depth:' belongs in an 'interpretation:' or "
                                    "'decomposition:' section");
              return;
            }
            std::size_t k = static_cast<std::size_t>(section);
            if (depth_at[k]) {
              ctx.diagnostics.error(st.span,
                                    fmt::format("duplicate 'maximum depth:' in the {} "
                                                "section (first at line {})",
                                                section_name(section), depth_at[k]->span.line));
              return;
            }
            depth_at[k] = &st;
            if (auto v = whole(ctx, s.value, "the maximum depth", 1, 1e6)) {
              auto depth = static_cast<std::uint32_t>(*v);
              (section == ast::Section::Interpretation ? ctx.depth_interpretation
                                                       : ctx.depth_decomposition) = depth;
            }
          } else if constexpr (std::is_same_v<T, ast::Tropism>) {
            if (!once(tropism_at, st, "tropism:")) return;
            std::optional<double> v[4] = {fold(s.x, ctx, "tropism"), fold(s.y, ctx, "tropism"),
                                          fold(s.z, ctx, "tropism"), fold(s.e, ctx, "tropism")};
            if (v[0] && v[1] && v[2] && v[3]) {
              if (*v[0] == 0 && *v[1] == 0 && *v[2] == 0) {
                ctx.diagnostics.error(s.x.span, "the tropism vector must not be zero");
                return;
              }
              ctx.tropism = std::array<double, 4>{*v[0], *v[1], *v[2], *v[3]};
            }
          } else if constexpr (std::is_same_v<T, ast::Production>) {
            ctx.productions.push_back({&s, section, st.span});
          }
        },
        st.body);
  }
  if (!ctx.axiom && !ctx.syntax_errors)
    ctx.diagnostics.error(Span{0, 1, 1, 0}, "the file has no 'axiom:'");
  if (ctx.options.derivation_length) ctx.derivation_length = *ctx.options.derivation_length;
  if (ctx.options.seed) ctx.seed = *ctx.options.seed;
  for (const auto& [name, value] : ctx.options.defines)
    if (!used_override[name] && ctx.tables.count(name) == 0) ctx.unknown_defines.push_back(name);
}

}  // namespace lsys::passes
