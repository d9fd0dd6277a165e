// A cpfg object's view file (.v) and the functions it names: `function: FILE.func [samples]`
// appends one, `function set: FILE.fset` replaces them with a gallery's items; func(id, x)
// reads item id (from 1). The view file is the one the object's `specifications` gives on
// cpfg's command line with the .l file, else the .v file of the same name beside it.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "companions.hpp"
#include "lsys/compiler/diagnostics.hpp"
#include "lsys/compiler/source.hpp"
#include "lsys/ir/program.hpp"
#include "preprocess.hpp"

namespace lsys::cpfg {

// The companions of the cpfg file `lsystem`: its view file and animate file (else X.v and X.a
// beside it), and the colour map (-m) or materials (-M) on the same command line.
struct Companions {
  std::optional<std::string> view, animation, colours;
  bool materials = false;
};
Companions find_companions(const std::string& lsystem);

// The functions and curves the view file names (`curve: FILE [samples]` appends a curve for
// curveX/Y/Z and curveGAL), read from the files beside it. A file that is missing or
// malformed is reported as a warning and gives 0 everywhere, as in cpfg.
// The other lines that change the picture are the turtle's settings. When the functions come
// from a gallery (`function set:` last), cpfg's window defines each item's name as its id for
// the L-system (`func(BR_ANGLE, x)`): `gallery_names`, "" for an item without one.
struct ViewData {
  std::vector<ir::CpfgFunction> functions;
  std::vector<ir::CpfgCurve> curves;
  std::vector<std::string> gallery_names;
  std::optional<Animation> animation;
  ir::CpfgView settings;
};
ViewData read_companions(const std::string& lsystem, SourceSet& sources, Diagnostics& diagnostics,
                         const PreprocessOptions& options);

}  // namespace lsys::cpfg
