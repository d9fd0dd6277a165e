// The expression evaluator: a stack machine over the Program's bytecode, no allocation.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>

#include "lsys/core/random.hpp"
#include "lsys/derive/derive.hpp"

namespace lsys::derive {

inline constexpr std::uint32_t kMaxStack = 256;

// cpfg's `%`: C's remainder of the operands truncated to integers (its sign the left one's).
inline double cpfg_remainder(double a, double b) {
  const double ta = std::trunc(a), tb = std::trunc(b);
  if (tb == 0) throw DerivationError(fmt::format("{} % {}: a remainder of division by 0", a, b));
  return std::fmod(ta, tb);
}

// Past this many backward jumps a cpfg loop is taken to run for ever.
inline constexpr std::uint64_t kMaxLoops = 10'000'000;

// Throws DerivationError on a table index out of range. `Random` gives uniform() and
// normal() draws (and, with kCpfg, cpfg's seed() and print()). With kCpfg, division and remainder
// are cpfg's: a division by 0 divides by 1, and `%` is the remainder of the operands truncated to
// integers; `variables` are cpfg's.
template <bool kCpfg = false, typename Random = core::Random>
double evaluate(const ir::Program& p, const ir::Expr& x, const double* formals, Random* random,
                double* variables = nullptr) {
  std::array<double, kMaxStack> stack;
  [[maybe_unused]] std::uint64_t loops = 0;
  std::uint32_t sp = 0;
  const ir::Instr* code = p.code.data();
  for (std::uint32_t pc = x.begin; pc < x.end; ++pc) {
    const ir::Instr in = code[pc];
    switch (in.op) {
      case ir::Op::Const: stack[sp++] = p.constants[in.arg]; break;
      case ir::Op::Formal: stack[sp++] = formals[in.arg]; break;
      case ir::Op::Neg: stack[sp - 1] = -stack[sp - 1]; break;
      case ir::Op::Not: stack[sp - 1] = stack[sp - 1] == 0; break;
      case ir::Op::Truth: stack[sp - 1] = stack[sp - 1] != 0; break;
#define LSYS_BINARY(OP, EXPR)                  \
  case ir::Op::OP: {                           \
    double b = stack[--sp];                    \
    double a = stack[sp - 1];                  \
    stack[sp - 1] = static_cast<double>(EXPR); \
    break;                                     \
  }
        LSYS_BINARY(Add, a + b)
        LSYS_BINARY(Sub, a - b)
        LSYS_BINARY(Mul, a * b)
        LSYS_BINARY(Div, (kCpfg && b == 0) ? a : a / b)
        LSYS_BINARY(Mod, kCpfg ? cpfg_remainder(a, b) : std::fmod(a, b))
        LSYS_BINARY(Pow, std::pow(a, b))
        LSYS_BINARY(Lt, a < b)
        LSYS_BINARY(Le, a <= b)
        LSYS_BINARY(Gt, a > b)
        LSYS_BINARY(Ge, a >= b)
        LSYS_BINARY(Eq, a == b)
        LSYS_BINARY(Ne, a != b)
#undef LSYS_BINARY
      case ir::Op::Jump:
        if constexpr (kCpfg)
          if (in.arg <= pc && ++loops > kMaxLoops)
            throw DerivationError(
                fmt::format("a loop ran {} times (does it ever end?)", kMaxLoops));
        pc = in.arg - 1;
        break;
      case ir::Op::Var: stack[sp++] = variables[in.arg]; break;
      case ir::Op::VarAt:
        stack[sp - 1] = variables[in.arg + static_cast<std::size_t>(stack[sp - 1])];
        break;
      case ir::Op::SetVarAt:
        sp -= 2;
        variables[in.arg + static_cast<std::size_t>(stack[sp])] = stack[sp + 1];
        break;
      case ir::Op::SetVar: variables[in.arg] = stack[--sp]; break;
      case ir::Op::Pop: --sp; break;
      case ir::Op::SetFormal:
        // Only the cpfg engine's programs assign to formals, and it hands writable ones.
        if constexpr (kCpfg) const_cast<double*>(formals)[in.arg] = stack[sp - 1];
        --sp;
        break;
      case ir::Op::SRand:
        if constexpr (kCpfg) random->seed(stack[sp - 1]);
        stack[sp - 1] = 0;
        break;
      case ir::Op::Curve:
        if (in.arg == 3) {
          if constexpr (kCpfg) stack[sp - 1] = random->curve(3, stack[sp - 1], 0);
        } else {
          --sp;
          if constexpr (kCpfg) stack[sp - 1] = random->curve(in.arg, stack[sp - 1], stack[sp]);
        }
        break;
      case ir::Op::Draw:
        --sp;
        if constexpr (kCpfg)
          stack[sp - 1] = in.arg == 0 ? random->beta(stack[sp - 1], stack[sp])
                                      : random->binomial(stack[sp - 1], stack[sp]);
        break;
      case ir::Op::Func:
        --sp;
        if constexpr (kCpfg) stack[sp - 1] = random->function(stack[sp - 1], stack[sp]);
        break;
      case ir::Op::Print: {
        const std::uint32_t n = in.arg & 31;
        sp -= n;
        if constexpr (kCpfg) random->print(p.strings[in.arg >> 5], &stack[sp], n);
        stack[sp++] = 0;
        break;
      }
      case ir::Op::FileOpen:
        if constexpr (kCpfg) stack[sp++] = random->open(p.strings[in.arg], p.strings[in.arg + 1]);
        break;
      case ir::Op::FilePrint: {
        const std::uint32_t n = in.arg & 31;
        sp -= n;
        if constexpr (kCpfg)
          random->file_print(stack[sp - 1], p.strings[in.arg >> 5], &stack[sp], n);
        stack[sp - 1] = 0;
        break;
      }
      case ir::Op::FileClose:  // fflush (arg 1) has nothing to do: files are written at the end
        if constexpr (kCpfg)
          if (in.arg == 0) random->close(stack[sp - 1]);
        stack[sp - 1] = 0;
        break;
      case ir::Op::FileScan: {
        const ir::Program::Scan& s = p.scans[in.arg];
        sp -= static_cast<std::uint32_t>(std::count(s.element.begin(), s.element.end(), true));
        if constexpr (kCpfg)
          stack[sp - 1] =
              random->scan(stack[sp - 1], s, p.strings[s.format], variables, &stack[sp]);
        break;
      }
      case ir::Op::Stop:
        if constexpr (kCpfg) random->stopped = true;
        break;
      case ir::Op::JumpIfFalse:
        if (stack[--sp] == 0) pc = in.arg - 1;
        break;
      case ir::Op::Index: {
        const auto& t = p.tables[in.arg];
        double k = std::floor(stack[sp - 1]);
        if (!(k >= 0 && k < static_cast<double>(t.size())))
          throw DerivationError(fmt::format("index {} is out of range of table '{}' ({} {})",
                                            stack[sp - 1], p.table_names[in.arg], t.size(),
                                            t.size() == 1 ? "entry" : "entries"));
        stack[sp - 1] = t[static_cast<std::size_t>(k)];
        break;
      }
      case ir::Op::Call: {
        auto f = static_cast<ir::Function>(in.arg);
        std::uint32_t n =
            (f == ir::Function::Atan2 || f == ir::Function::Min || f == ir::Function::Max) ? 2
            : f == ir::Function::Clamp                                                     ? 3
                                                                                           : 1;
        sp -= n;
        stack[sp] = ir::apply(f, &stack[sp]);
        ++sp;
        break;
      }
      case ir::Op::Rand: {
        double b = stack[--sp];
        double a = stack[sp - 1];
        stack[sp - 1] = a + (b - a) * random->uniform();
        break;
      }
      case ir::Op::NRand: {
        double sd = stack[--sp];
        double mean = stack[sp - 1];
        stack[sp - 1] = mean + sd * random->normal();
        break;
      }
    }
  }
  return sp > 0 ? stack[sp - 1] : 0;
}

}  // namespace lsys::derive
