// The C preprocessor that cpfg runs over its files, our own: comments, line splices,
// `#define` with and without arguments (`#` and `##` in their bodies), `#undef`,
// `#include "FILE"`, `#if/#ifdef/#ifndef/#elif/#else/#endif` with `defined` and C's integer
// operators, `#error`; `#pragma` and `#line` are passed over. A `#` that starts a line but
// is not followed by a directive name (cpfg's width module `#(0.1)`) is text. Every byte of
// the result remembers where it came from, so that diagnostics point into the files the user
// wrote: a macro's expansion points at the macro's name where it is used.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "lsys/compiler/diagnostics.hpp"
#include "lsys/compiler/source.hpp"

namespace lsys::cpfg {

struct MappedText {
  std::string text;
  std::vector<Span> origin;  // one per byte of text (length 1)

  void append(char c, Span at) {
    text.push_back(c);
    origin.push_back(at);
  }
};

struct PreprocessOptions {
  // NAME=VALUE from the command line: defined before the file, and kept over the file's own
  // `#define` of the same name.
  std::vector<std::pair<std::string, double>> defines;
  // Searched by `#include` after the including file's folder.
  std::vector<std::string> include_paths;
  // NAME=VALUE that cpfg itself passes to its preprocessor (a function gallery's item names,
  // where its window reads them): defined before the file, which may #undef or redefine them.
  std::vector<std::pair<std::string, double>> predefined;
};

struct Preprocessed {
  MappedText text;
  std::set<std::string, std::less<>> defined;  // every macro name the files #define
};

// Preprocesses the file `file` of `sources` (files it includes are added to `sources`).
Preprocessed preprocess(std::uint32_t file, SourceSet& sources, Diagnostics& diagnostics,
                        const PreprocessOptions& options);

}  // namespace lsys::cpfg
