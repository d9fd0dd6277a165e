// The derived string as text (module sequence notation) or JSON.
#include <fmt/format.h>

#include "lsys/derive/derive.hpp"

namespace lsys::derive {

namespace {

// Buffers formatted output and hands it to the stream in large blocks.
class Writer {
 public:
  explicit Writer(std::ostream& out) : out_(out) {}
  ~Writer() { flush(); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  fmt::memory_buffer& buffer() { return buf_; }
  void maybe_flush() {
    if (buf_.size() > (1u << 20)) flush();
  }
  void flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
  }

 private:
  std::ostream& out_;
  fmt::memory_buffer buf_;
};

// A cpfg file's parameters are single precision: written as the shortest text of the float.
void number(fmt::memory_buffer& b, double v, bool json, bool single) {
  if (json && !std::isfinite(v))
    fmt::format_to(std::back_inserter(b), "null");
  else if (single)
    fmt::format_to(std::back_inserter(b), "{}", static_cast<float>(v));
  else
    fmt::format_to(std::back_inserter(b), "{}", v);
}

}  // namespace

void write_text(std::ostream& out, const ir::Program& p, const String& string) {
  bool spaced = false;
  for (const ir::Symbol& s : p.symbols) spaced = spaced || s.name.size() > 1;
  Writer w(out);
  bool first = true;
  string.for_each(p, [&](ir::SymbolId sym, const double* params) {
    auto& b = w.buffer();
    if (spaced && !first) b.push_back(' ');
    first = false;
    const ir::Symbol& s = p.symbols[sym];
    b.append(s.name.data(), s.name.data() + s.name.size());
    if (s.arity) {
      b.push_back('(');
      for (std::uint32_t k = 0; k < s.arity; ++k) {
        if (k) b.append(std::string_view(", "));
        number(b, params[k], false, p.cpfg);
      }
      b.push_back(')');
    }
    w.maybe_flush();
  });
  w.buffer().push_back('\n');
}

void write_json(std::ostream& out, const ir::Program& p, const String& string) {
  Writer w(out);
  w.buffer().push_back('[');
  bool first = true;
  string.for_each(p, [&](ir::SymbolId sym, const double* params) {
    auto& b = w.buffer();
    if (!first) b.push_back(',');
    first = false;
    b.append(std::string_view("[\""));
    for (char c : p.symbols[sym].name) {
      if (c == '\\' || c == '"') b.push_back('\\');
      b.push_back(c);
    }
    b.push_back('"');
    for (std::uint32_t k = 0; k < p.symbols[sym].arity; ++k) {
      b.push_back(',');
      number(b, params[k], true, p.cpfg);
    }
    b.push_back(']');
    w.maybe_flush();
  });
  w.buffer().append(std::string_view("]\n"));
}

}  // namespace lsys::derive
