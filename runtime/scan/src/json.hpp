// The JSON of a cloud comparison as an object, for compare.cpp's to_json and for
// fidelity.cpp's, which nests one per seed.
#pragma once

#include <nlohmann/json.hpp>

#include "lsys/scan/compare.hpp"

namespace lsys::scan::detail {

nlohmann::ordered_json json_of(const CloudComparison& c);

}  // namespace lsys::scan::detail
