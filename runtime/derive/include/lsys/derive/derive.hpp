// The derivation engine: Program IR → module string after n parallel rewriting steps.
//
// A module string is a structure of arrays: one symbol id per module (one byte when the
// alphabet has at most 256 symbols, else two) and one stream of double parameters in module
// order. A module's parameters are found from a running cursor and the arity of each symbol;
// the param offset of every kCheckpoint-th module is kept so that chunks can start anywhere
// on a checkpoint. A step is two passes over chunks (size, then write), so it runs on all
// cores with output identical for any thread count; random draws are keyed by
// (seed, step, position).
#pragma once

#include "lsys/core/error.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "lsys/ir/program.hpp"

namespace lsys::derive {

inline constexpr std::size_t kCheckpoint = 4096;

// Storage for buffers, from the heap; on Linux the whole 2 MiB pages inside a block ask for
// transparent huge pages, so that first touching a string costs a fault per 2 MiB rather
// than per 4 KiB. Throws std::bad_alloc.
void* allocate_bytes(std::size_t bytes);
void free_bytes(void* p);

// A fixed-size array of a trivial type that is not zero-filled when allocated.
template <typename T>
class Buffer {
 public:
  Buffer() = default;
  explicit Buffer(std::size_t n)
      : data_(static_cast<T*>(allocate_bytes(n * sizeof(T)))), size_(n), capacity_(n) {}
  T* data() { return data_.get(); }
  const T* data() const { return data_.get(); }
  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return data_.get()[i]; }
  const T& operator[](std::size_t i) const { return data_.get()[i]; }
  std::size_t bytes() const { return capacity_ * sizeof(T); }  // allocated
  void truncate(std::size_t n) { size_ = n < size_ ? n : size_; }

 private:
  struct Free {
    void operator()(T* p) const { free_bytes(p); }
  };
  std::unique_ptr<T, Free> data_;
  std::size_t size_ = 0, capacity_ = 0;
};

template <typename Sym>
struct ModuleString {
  using value_type = Sym;
  Buffer<Sym> symbols;
  Buffer<double> params;
  Buffer<std::uint64_t> checkpoints;  // param offset of module k * kCheckpoint
  std::size_t size() const { return symbols.size(); }
  std::size_t bytes() const { return symbols.bytes() + params.bytes() + checkpoints.bytes(); }
};

// The string of a derivation, whichever symbol width the alphabet needed.
class String {
 public:
  String() = default;
  explicit String(ModuleString<std::uint8_t> s) : s_(std::move(s)) {}
  explicit String(ModuleString<std::uint16_t> s) : s_(std::move(s)) {}

  std::size_t size() const;
  std::size_t bytes() const;
  ir::SymbolId symbol(std::size_t i) const;
  // Visits each module as (symbol, pointer to its parameters).
  void for_each(const ir::Program& p,
                const std::function<void(ir::SymbolId, const double*)>& f) const;

  template <typename Sym>
  const ModuleString<Sym>* as() const {
    return std::get_if<ModuleString<Sym>>(&s_);
  }
  template <typename Sym>
  ModuleString<Sym>* as() {
    return std::get_if<ModuleString<Sym>>(&s_);
  }

 private:
  std::variant<ModuleString<std::uint8_t>, ModuleString<std::uint16_t>> s_;
};

struct Options {
  std::uint32_t steps = 0;
  std::uint64_t seed = 0;
  unsigned threads = 0;           // 0: every core
  std::uint64_t max_modules = 0;  // 0: sized to the machine's memory
  // Called after each step with the step number and the string's size.
  std::function<void(std::uint32_t, std::uint64_t)> progress;
  // When set, called with the string and the number of steps made so far, once the axiom is
  // set up and after every step (its decomposition included): the environment of an
  // environmentally-sensitive L-system writes its answers into the query modules there, before
  // the next step reads them. It may change parameters, never modules. runtime/grow sets it,
  // since the answers come from the turtle, which sits above the engine.
  std::function<void(String&, std::uint32_t)> environment;
  // Where a cpfg file's fopen(NAME, "w" or "a") writes: NAME is relative to it and may not
  // leave it. The files appear (each written whole, then renamed) when the derivation ends.
  std::string output_folder = ".";
};

struct Stats {
  std::uint64_t modules = 0;
  std::uint32_t steps = 0;
  double seconds = 0;
  std::uint64_t peak_bytes = 0;  // largest sum of the live strings' buffers during a step
};

struct Result {
  String string;
  Stats stats;
};

// A derivation that cannot go on: a limit passed, a table index out of range. A user error.
struct DerivationError : core::InputError {
  using core::InputError::InputError;
};

// The default module limit: what fits in about half of this machine's memory.
std::uint64_t default_max_modules();

Result derive(const ir::Program& program, const Options& options);
// Applies the interpretation rules (up to their maximum depth) to a derived string.
String interpret(const ir::Program& program, const String& string, const Options& options);
// The same, and where modules went: each entry of `modules`, an index into `string` (in
// ascending order), becomes the index of the interpreted string where that module's
// interpretation starts, so that what lies before it there is the interpretation of what lay
// before the module.
String interpret(const ir::Program& program, const String& string, const Options& options,
                 std::vector<std::uint64_t>& modules);

void write_text(std::ostream& out, const ir::Program& program, const String& string);
void write_json(std::ostream& out, const ir::Program& program, const String& string);

}  // namespace lsys::derive
