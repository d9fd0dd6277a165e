// Derivation as cpfg performs it, for the programs of cpfg files (ir::Program::cpfg): the old
// string scanned left to right, each position rewritten by the first production (in file
// order) whose predecessor of one or more modules, right context, left context and condition
// hold, or drawn among all of them in a stochastic L-system (one drand48 draw per position,
// unseeded as cpfg runs headless); decomposition applied to every module written, a bare '%'
// that nothing rewrites cutting its branch; parameters stored in single precision; `ran` and
// `nran` drawn from cpfg's own erand48 sequence. Contexts follow cpfg: ignored modules
// (brackets too, under 'consider:') are skipped on the right, brackets always shape the left.
// One thread: the results depend on the order of the draws.
#pragma once

#include "lsys/derive/derive.hpp"

namespace lsys::derive {

Result derive_cpfg(const ir::Program& program, const Options& options);
// The homomorphism (interpretation rules) applied to a derived string, each module to the
// rule set's maximum depth; `marks` as in interpret().
String interpret_cpfg(const ir::Program& program, const String& string, const Options& options,
                      std::vector<std::uint64_t>* marks);

}  // namespace lsys::derive
