// One line of a cpfg view file that changes the turtle's interpretation: `label` is the text
// up to and including its first ':', as cpfg compares it, `value` the rest. Camera lines other
// than the viewpoint and lines lsys does not use are passed over.
#pragma once

#include <filesystem>
#include <string>

#include "lsys/ir/cpfg_view.hpp"

namespace lsys::cpfg {

// Returns why the line cannot be used (the caller warns), or "".
std::string read_view_setting(const std::string& label, const std::string& value,
                              const std::filesystem::path& dir, ir::CpfgView& view);

}  // namespace lsys::cpfg
