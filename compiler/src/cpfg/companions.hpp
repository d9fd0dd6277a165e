// The files a cpfg view file and command line name beside the L-system: Bezier surfaces
// (.s), contours (.con), colour maps (.map) and materials (.mat). Each reader returns why the
// file cannot be used, or "" (the caller warns and goes on without it, as cpfg does).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lsys/ir/cpfg_view.hpp"

namespace lsys::cpfg {

// The blank-separated words of `text`.
std::vector<std::string> words(const std::string& text);

// `surface: X FILE SIZE [S T]`: the patches of FILE scaled so that its SIZE becomes `size`.
// `s` and `t` of 0 take the file's PRECISION line (both its S value, as cpfg reads it; 5
// without one), clamped to 1..10.
std::string read_surface(const std::string& file, double size, std::uint32_t s, std::uint32_t t,
                         ir::CpfgSurface& out);

// `contour: N FILE`: versions 1.1 to 1.3 ('cver 1 x') and the older 'N DIM open|closed' head.
std::string read_contour(const std::string& file, ir::CpfgContour& out);

// An animate file (.a): `first frame:`, `last frame:` (-1: the derivation length), `step:`,
// or `frame intervals: a-b [step s], ...` instead; frames are derivation steps.
struct Animation {
  std::int64_t first = 1, last = 1, step = 1;
  std::vector<std::array<std::int64_t, 3>> intervals;  // a, b, step (0: the file's step)
};

// The frames of an animation of a derivation of `length` steps, ascending, each at most
// `length`.
std::vector<std::uint32_t> frames_of(const Animation& a, std::uint32_t length);

// An animate file: `keyword: value` lines, those lsys does not use passed over.
std::string read_animation(const std::string& file, Animation& out);

// A colour map: 256 RGB byte triples. Materials: 15-byte records (index, transparency,
// ambient, diffuse, emission, specular RGB, shininess); a material's colour is its diffuse
// colour, the background material 0's emission, and indices without a record are white.
std::string read_colour_map(const std::string& file, ir::CpfgView& view);
std::string read_materials(const std::string& file, ir::CpfgView& view);

}  // namespace lsys::cpfg
