// Pass "lower": the checked statements → Program IR. Symbols are numbered in order of first
// appearance; constant subexpressions are folded; the rest becomes stack bytecode.
#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>

#include "lsys/ir/turtle_alphabet.hpp"
#include "passes.hpp"

namespace lsys::passes {

namespace {

using Slots = std::map<std::string, std::uint32_t, std::less<>>;

// cpfg's calls that evaluate their arguments and then act: the instruction, its argument and
// whether it draws (docs/cpfg.md; tfunc is func over cpfg's galleries' range).
struct Effect {
  std::string_view name;
  ir::Op op;
  std::uint32_t arg;
  bool draws;
};
constexpr Effect kEffects[] = {
    {"func", ir::Op::Func, 0, false},        {"tfunc", ir::Op::Func, 0, false},
    {"bran", ir::Op::Draw, 0, true},         {"biran", ir::Op::Draw, 1, true},
    {"curveX", ir::Op::Curve, 0, false},     {"curveY", ir::Op::Curve, 1, false},
    {"curveZ", ir::Op::Curve, 2, false},     {"curveGAL", ir::Op::Curve, 3, false},
    {"srand", ir::Op::SRand, 0, true},       {"stop", ir::Op::Stop, 0, false},
    {"fclose", ir::Op::FileClose, 0, false}, {"fflush", ir::Op::FileClose, 1, false},
};

class Lowering {
 public:
  explicit Lowering(const Context& ctx) : ctx_(ctx) {}

  ir::SymbolId symbol(const std::string& name, std::size_t arity) {
    auto key = std::make_pair(name, static_cast<std::uint32_t>(arity));
    auto [it, inserted] = ids_.try_emplace(key, static_cast<ir::SymbolId>(p_.symbols.size()));
    if (inserted) p_.symbols.push_back(ir::Symbol{name, key.second});
    return it->second;
  }

  // The symbol of a structural turtle module ('[', ']', '%'), which takes no parameters.
  ir::SymbolId structural(ir::TurtleAction action) {
    return symbol(std::string(ir::turtle_name(action)), 0);
  }

  bool constant(const ast::Expr& e, const Slots& slots) const {
    if ((e.kind == ast::Expr::Kind::Variable || e.kind == ast::Expr::Kind::Index) && ctx_.cpfg)
      return false;
    if (e.kind == ast::Expr::Kind::Variable && slots.count(e.text) != 0) return false;
    if (e.kind == ast::Expr::Kind::Call && has_effect(e.text)) return false;
    if (e.kind == ast::Expr::Kind::String) return false;
    for (const ast::Expr& a : e.args)
      if (!constant(a, slots)) return false;
    return true;
  }

  std::uint32_t expression(const ast::Expr& e, const Slots& slots) {
    return code([&] { emit(e, slots); });
  }

  // The code `body` emits, as one expression (its id); a block of statements leaves 0 on the
  // stack.
  template <typename Body>
  std::uint32_t code(Body&& body) {
    ir::Expr x;
    x.begin = static_cast<std::uint32_t>(p_.code.size());
    depth_ = max_depth_ = 0;
    random_ = false;
    body();
    x.end = static_cast<std::uint32_t>(p_.code.size());
    x.stack = max_depth_;
    x.uses_random = random_;
    p_.exprs.push_back(x);
    return static_cast<std::uint32_t>(p_.exprs.size() - 1);
  }

  ir::Program run() {
    p_.name = ctx_.name;
    p_.derivation_length = ctx_.derivation_length;
    p_.seed = ctx_.seed;
    if (ctx_.blocks) p_.ring = ctx_.blocks->ring;
    if (ctx_.view) {
      p_.functions = ctx_.view->functions;
      p_.curves = ctx_.view->curves;
      p_.view = ctx_.view->settings;
      if (ctx_.view->animation)
        p_.view.frames = cpfg::frames_of(*ctx_.view->animation, p_.derivation_length);
    }
    if (ctx_.cpfg) {
      // Run headless, cpfg never seeds its generator: 'Seed:' only makes the L-system
      // stochastic. --seed seeds it as cpfg's window does.
      p_.cpfg = true;
      p_.seed = ctx_.options.seed.value_or(0);
      p_.stochastic = ctx_.stochastic;
      p_.homomorphism_seed = ctx_.homomorphism_seed;
      p_.cpfg_window = ctx_.options.cpfg_window;
    }
    p_.angle = ctx_.cpfg ? p_.view.angle : ctx_.angle;
    p_.tables = ctx_.table_values;
    p_.table_names = ctx_.table_names;
    if (ctx_.tropism) {
      const auto& t = *ctx_.tropism;
      double n = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
      p_.has_tropism = true;
      p_.tropism = {t[0] / n, t[1] / n, t[2] / n};
      p_.tropism_strength = t[3];
    }
    if (ctx_.cpfg) globals();
    const bool axiom_exprs = axiom_reads_state(ctx_);
    for (const ast::Module& m : ctx_.axiom->modules) {
      p_.axiom.push_back(symbol(m.name, m.args.size()));
      for (const ast::Expr& a : m.args) {
        p_.axiom_params.push_back(axiom_exprs ? 0 : *fold(a, ctx_, "the axiom"));
        if (axiom_exprs) p_.axiom_exprs.push_back(expression(a, {}));
      }
    }
    if (ctx_.blocks) {
      p_.start = block(ctx_.blocks->start, {});
      p_.end = block(ctx_.blocks->end, {});
      p_.start_each = block(ctx_.blocks->start_each, {});
      p_.end_each = block(ctx_.blocks->end_each, {});
    }
    for (const ProductionRef& ref : ctx_.productions) {
      ir::RuleSet& set = ref.section == ast::Section::Productions     ? p_.productions
                         : ref.section == ast::Section::Decomposition ? p_.decomposition
                                                                      : p_.interpretation;
      sub_rule_ = ref.lsystem != 0;
      set.rules.push_back(rule(*ref.production, ref.span.line));
      set.rules.back().lsystem = ref.lsystem;
    }
    sub_rule_ = false;
    p_.decomposition.maximum_depth = ctx_.depth_decomposition;
    p_.interpretation.maximum_depth = ctx_.depth_interpretation;
    p_.left_bracket = structural(ir::TurtleAction::Push);
    p_.right_bracket = structural(ir::TurtleAction::Pop);
    p_.cut = structural(ir::TurtleAction::Cut);
    for (ir::RuleSet* set : {&p_.productions, &p_.decomposition, &p_.interpretation}) {
      set->by_symbol.assign(p_.symbols.size(), {});
      for (std::uint32_t i = 0; i < set->rules.size(); ++i)
        set->by_symbol[set->rules[i].predecessor].push_back(i);
    }
    p_.skipped_in_context = skipped_in_context(p_, ctx_.context_list, ctx_.cpfg);
    p_.number = ctx_.number;
    for (const SubLsystem& l : ctx_.sub_lsystems)
      p_.sub_lsystems.push_back({l.number, skipped_in_context(p_, l.context_list, true),
                                 l.homomorphism_seed, l.depth_decomposition, l.depth_interpretation,
                                 l.stochastic, l.ring});
    return std::move(p_);
  }

 private:
  // cpfg's variables of the L-system: Q and Z (the step, the derivation length) when the file
  // gives a derivation length, and every name its header blocks and axiom use.
  void globals() {
    for (const ast::Statement* st : ctx_.statements)
      if (std::holds_alternative<ast::DerivationLength>(st->body)) {
        p_.step_variable = variable("Q");
        p_.length_variable = variable("Z");
        break;
      }
    if (!ctx_.blocks || ctx_.blocks->arrays.empty()) return;
    // Each array takes a run of variables, row by row; Define: sets them before Start:.
    for (const ast::ArrayDecl& a : ctx_.blocks->arrays) {
      Array& array = arrays_[a.name];
      array.base = static_cast<std::uint32_t>(p_.variables.size());
      std::uint32_t total = 1;
      for (const ast::Expr& d : a.dimensions) {
        array.sizes.push_back(static_cast<std::uint32_t>(*fold(d, ctx_, "an array's size")));
        total *= array.sizes.back();
      }
      for (std::uint32_t k = 0; k < total; ++k)
        p_.variables.push_back(fmt::format("{}[{}]", a.name, k));
      array.total = total;
    }
    p_.arrays = code([&] {
      for (const ast::ArrayDecl& a : ctx_.blocks->arrays) {
        const Array& array = arrays_.at(a.name);
        for (std::uint32_t k = 0; k < a.values.size() && k < array.total; ++k) {
          emit(a.values[k], {});
          push(ir::Op::SetVar, array.base + k, -1);
        }
      }
      push(ir::Op::Const, constant_index(0), 1);
    });
  }

  // The offset of an array's element: each subscript clamped to its size (as cpfg does) and
  // truncated, row by row.
  void element(const std::string& name, const std::vector<ast::Expr>& subscripts,
               const Slots& slots) {
    const Array& a = arrays_.at(name);
    for (std::size_t k = 0; k < subscripts.size(); ++k) {
      if (k > 0) {  // the offset so far times this dimension's size, plus its subscript
        push(ir::Op::Const, constant_index(a.sizes[k]), 1);
        push(ir::Op::Mul, 0, -1);
      }
      emit(subscripts[k], slots);
      push(ir::Op::Const, constant_index(0), 1);
      push(ir::Op::Const, constant_index(a.sizes[k] - 1.0), 1);
      push(ir::Op::Call, static_cast<std::uint32_t>(ir::Function::Clamp), -2);
      push(ir::Op::Call, static_cast<std::uint32_t>(ir::Function::Floor), 0);
      if (k > 0) push(ir::Op::Add, 0, -1);
    }
  }

  // A sub-L-system's rules see none of the first L-system's variables but Q and Z.
  std::uint32_t variable(const std::string& name) {
    if (auto g = globals_.find(name);
        g != globals_.end() && (!sub_rule_ || name == "Q" || name == "Z"))
      return g->second;
    auto& scope = locals_ ? *locals_ : globals_;
    auto [it, inserted] = scope.try_emplace(name, static_cast<std::uint32_t>(p_.variables.size()));
    if (inserted) p_.variables.push_back(locals_ ? fmt::format("{} (line {})", name, line_) : name);
    return it->second;
  }

  // A block as one expression run for its effect; kNoExpr when empty.
  std::uint32_t block(const std::vector<ast::Code>& block_code, const Slots& slots) {
    if (block_code.empty()) return ir::kNoExpr;
    return code([&] {
      statements(block_code, slots);
      push(ir::Op::Const, constant_index(0), 1);
    });
  }

  void statements(const std::vector<ast::Code>& code, const Slots& slots) {
    using K = ast::Code::Kind;
    for (const ast::Code& c : code) {
      const auto top = static_cast<std::uint32_t>(p_.code.size());
      switch (c.kind) {
        case K::Assign:
          if (!c.target_index.empty()) {
            element(c.target, c.target_index, slots);
            emit(c.value, slots);
            push(ir::Op::SetVarAt, arrays_.at(c.target).base, -2);
            break;
          }
          emit(c.value, slots);
          if (auto f = slots.find(c.target); f != slots.end())
            push(ir::Op::SetFormal, f->second, -1);
          else
            push(ir::Op::SetVar, variable(c.target), -1);
          break;
        case K::Evaluate:
          emit(c.value, slots);
          push(ir::Op::Pop, 0, -1);
          break;
        case K::If: {
          emit(c.value, slots);
          const std::size_t to_else = p_.code.size();
          push(ir::Op::JumpIfFalse, 0, -1);
          statements(c.body, slots);
          if (c.otherwise.empty()) {
            patch(to_else);
            break;
          }
          const std::size_t to_end = p_.code.size();
          push(ir::Op::Jump, 0, 0);
          patch(to_else);
          statements(c.otherwise, slots);
          patch(to_end);
          break;
        }
        case K::While:
        case K::Do: {
          if (c.kind == K::Do) statements(c.body, slots);
          emit(c.value, slots);
          const std::size_t to_end = p_.code.size();
          push(ir::Op::JumpIfFalse, 0, -1);
          if (c.kind == K::While) statements(c.body, slots);
          push(ir::Op::Jump, top, 0);
          patch(to_end);
          break;
        }
      }
    }
  }

  ir::Rule rule(const ast::Production& p, std::uint32_t line) {
    ir::Rule r;
    r.line = line;
    std::map<std::string, std::uint32_t, std::less<>> locals;
    locals_ = &locals;
    line_ = line;
    Slots slots;
    auto bind = [&](const std::vector<ast::Pattern>& ps, std::vector<ir::SymbolId>* out) {
      for (const ast::Pattern& m : ps) {
        if (out) out->push_back(symbol(m.name, m.formals.size()));
        for (const ast::Formal& f : m.formals) slots.emplace(f.name, r.formal_count++);
      }
    };
    bind(p.left, &r.left);
    r.predecessor = symbol(p.predecessor.name, p.predecessor.formals.size());
    bind({p.predecessor}, nullptr);
    bind(p.predecessor_rest, &r.predecessor_rest);
    bind(p.right, &r.right);
    if (p.condition) {
      if (constant(*p.condition, slots)) {
        if (fold(*p.condition, ctx_, "a condition").value_or(0) == 0)
          r.condition = constant_expr(0);
      } else {
        r.condition = expression(*p.condition, slots);
      }
    }
    if (p.probability) r.probability = expression(*p.probability, slots);
    r.before = block(p.before, slots);
    r.after = block(p.after, slots);
    for (const ast::Module& m : p.successor) {
      ir::SuccessorModule s{symbol(m.name, m.args.size()), {}};
      for (const ast::Expr& a : m.args) s.args.push_back(expression(a, slots));
      r.successor.push_back(std::move(s));
    }
    locals_ = nullptr;
    return r;
  }

  std::uint32_t constant_expr(double v) {
    ast::Expr e = ast::Expr::make_number(v);
    return expression(e, {});
  }

  void push(ir::Op op, std::uint32_t arg, int effect) {
    p_.code.push_back(ir::Instr{op, arg});
    depth_ = static_cast<std::uint32_t>(static_cast<int>(depth_) + effect);
    if (depth_ > max_depth_) max_depth_ = depth_;
  }

  std::uint32_t constant_index(double v) {
    p_.constants.push_back(v);
    return static_cast<std::uint32_t>(p_.constants.size() - 1);
  }

  void patch(std::size_t at) { p_.code[at].arg = static_cast<std::uint32_t>(p_.code.size()); }

  void emit(const ast::Expr& e, const Slots& slots) {
    using K = ast::Expr::Kind;
    if (constant(e, slots)) {
      push(ir::Op::Const, constant_index(fold(e, ctx_, "an expression").value_or(0)), 1);
      return;
    }
    switch (e.kind) {
      case K::Number: push(ir::Op::Const, constant_index(e.number), 1); return;
      case K::Variable:
        if (auto f = slots.find(e.text); f != slots.end())
          push(ir::Op::Formal, f->second, 1);
        else
          push(ir::Op::Var, variable(e.text), 1);
        return;
      case K::Index:
        if (ctx_.cpfg) {
          element(e.text, e.args, slots);
          push(ir::Op::VarAt, arrays_.at(e.text).base, 0);
          return;
        }
        emit(e.args[0], slots);
        push(ir::Op::Index, ctx_.tables.at(e.text), 0);
        return;
      case K::String: return;  // only printf's format, taken by the call
      case K::Call: {
        if (e.text == "printf") {
          for (std::size_t i = 1; i < e.args.size(); ++i) emit(e.args[i], slots);
          p_.strings.push_back(e.args[0].text);
          const auto n = static_cast<std::uint32_t>(e.args.size() - 1);
          push(ir::Op::Print, static_cast<std::uint32_t>(p_.strings.size() - 1) << 5 | n,
               1 - static_cast<int>(n));
          return;
        }
        if (e.text == "fopen") {
          p_.strings.push_back(e.args[0].text);
          p_.strings.push_back(e.args[1].text);
          push(ir::Op::FileOpen, static_cast<std::uint32_t>(p_.strings.size() - 2), 1);
          return;
        }
        if (e.text == "fprintf") {
          for (std::size_t i = 0; i < e.args.size(); ++i)
            if (i != 1) emit(e.args[i], slots);
          p_.strings.push_back(e.args[1].text);
          const auto n = static_cast<std::uint32_t>(e.args.size() - 2);
          push(ir::Op::FilePrint, static_cast<std::uint32_t>(p_.strings.size() - 1) << 5 | n,
               -static_cast<int>(n));
          return;
        }
        if (e.text == "fscanf") {
          emit(e.args[0], slots);
          p_.strings.push_back(e.args[1].text);
          ir::Program::Scan scan{static_cast<std::uint32_t>(p_.strings.size() - 1), {}, {}};
          int offsets = 0;  // an element's offset in its array, on the stack above the file
          for (std::size_t i = 2; i < e.args.size(); ++i) {
            const ast::Expr& target = e.args[i].args[0];
            const bool in_array = target.kind == ast::Expr::Kind::Index;
            if (in_array) {
              element(target.text, target.args, slots);
              ++offsets;
            }
            scan.targets.push_back(in_array ? arrays_.at(target.text).base : variable(target.text));
            scan.element.push_back(in_array);
          }
          p_.scans.push_back(std::move(scan));
          push(ir::Op::FileScan, static_cast<std::uint32_t>(p_.scans.size() - 1), -offsets);
          return;
        }
        for (const Effect& f : kEffects)
          if (e.text == f.name) {
            for (const ast::Expr& a : e.args) emit(a, slots);
            random_ = random_ || f.draws;
            push(f.op, f.arg, 1 - static_cast<int>(e.args.size()));
            return;
          }
        for (const ast::Expr& a : e.args) emit(a, slots);
        int effect = 1 - static_cast<int>(e.args.size());
        if (e.text == "rand" || e.text == "nrand") {
          random_ = true;
          push(e.text == "rand" ? ir::Op::Rand : ir::Op::NRand, 0, effect);
        } else {
          push(ir::Op::Call, static_cast<std::uint32_t>(find_function(e.text)->function), effect);
        }
        return;
      }
      case K::Unary:
        emit(e.args[0], slots);
        push(e.text == "-" ? ir::Op::Neg : ir::Op::Not, 0, 0);
        return;
      case K::Conditional: {
        emit(e.args[0], slots);
        std::size_t to_else = p_.code.size();
        push(ir::Op::JumpIfFalse, 0, -1);
        emit(e.args[1], slots);
        std::size_t to_end = p_.code.size();
        push(ir::Op::Jump, 0, -1);
        patch(to_else);
        emit(e.args[2], slots);
        patch(to_end);
        return;
      }
      case K::Binary: {
        if (e.text == "&&" || e.text == "||") {
          // a && b: a ? truth(b) : 0      a || b: a ? 1 : truth(b)
          emit(e.args[0], slots);
          std::size_t to_other = p_.code.size();
          push(ir::Op::JumpIfFalse, 0, -1);
          if (e.text == "&&") {
            emit(e.args[1], slots);
            push(ir::Op::Truth, 0, 0);
          } else {
            push(ir::Op::Const, constant_index(1), 1);
          }
          std::size_t to_end = p_.code.size();
          push(ir::Op::Jump, 0, -1);
          patch(to_other);
          if (e.text == "&&") {
            push(ir::Op::Const, constant_index(0), 1);
          } else {
            emit(e.args[1], slots);
            push(ir::Op::Truth, 0, 0);
          }
          patch(to_end);
          return;
        }
        emit(e.args[0], slots);
        emit(e.args[1], slots);
        static const std::map<std::string, ir::Op, std::less<>> ops = {
            {"+", ir::Op::Add}, {"-", ir::Op::Sub}, {"*", ir::Op::Mul}, {"/", ir::Op::Div},
            {"%", ir::Op::Mod}, {"^", ir::Op::Pow}, {"<", ir::Op::Lt},  {"<=", ir::Op::Le},
            {">", ir::Op::Gt},  {">=", ir::Op::Ge}, {"==", ir::Op::Eq}, {"!=", ir::Op::Ne}};
        push(ops.at(e.text), 0, -1);
        return;
      }
    }
  }

  const Context& ctx_;
  ir::Program p_;
  std::map<std::pair<std::string, std::uint32_t>, ir::SymbolId> ids_;
  std::map<std::string, std::uint32_t, std::less<>> globals_;
  struct Array {
    std::uint32_t base = 0, total = 0;
    std::vector<std::uint32_t> sizes;
  };
  std::map<std::string, Array, std::less<>> arrays_;
  std::map<std::string, std::uint32_t, std::less<>>* locals_ = nullptr;  // of the rule lowered
  bool sub_rule_ = false;  // the rule lowered is a sub-L-system's
  std::uint32_t line_ = 0;
  std::uint32_t depth_ = 0, max_depth_ = 0;
  bool random_ = false;
};

}  // namespace

ir::Program lower(const Context& ctx) {
  return Lowering(ctx).run();
}

}  // namespace lsys::passes
