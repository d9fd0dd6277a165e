// Fuzz target: the extractor's one call, reconstruct (both modes, the exact grammar grown
// again), on tiny clouds. The first byte picks the slicing and whether the layer interval is
// left to the extractor; the rest are points, three signed 16-bit coordinates of a millimetre
// each. A cloud with no tree may be refused (lsys::core::InputError); a grammar that is
// written must compile with no diagnostic at all and be formatted.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>

#include "lsys/compiler/compile.hpp"
#include "lsys/compiler/printer.hpp"
#include "lsys/extractor/reconstruct.hpp"

namespace {

void check_clean(const std::string& text) {
  lsys::Compilation c = lsys::compile_source("extracted.lsys", text);
  lsys::ParsedSource again = lsys::parse_source("extracted.lsys", text);
  if (c.diagnostics.all().empty() && c.program && lsys::print(again.file, again.names) == text)
    return;
  std::ostringstream d;
  c.diagnostics.render(d, c.sources);
  std::fprintf(stderr, "extract_fuzz: the written grammar is not clean\n%s\n%s\n", text.c_str(),
               d.str().c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const unsigned selector = data[0];
  lsys::core::PointCloud cloud;
  for (std::size_t i = 1; i + 6 <= size; i += 6) {
    std::int16_t c[3];
    std::memcpy(c, data + i, sizeof c);
    cloud.points.emplace_back(c[0] * 0.001f, c[1] * 0.001f, c[2] * 0.001f);
  }
  lsys::extract::ReconstructOptions o;
  o.skeleton.slicing =
      selector % 2 == 0 ? lsys::extract::Slicing::Geodesic : lsys::extract::Slicing::Height;
  if ((selector / 2) % 4 != 0) o.skeleton.interval = 0.01 * ((selector / 2) % 4);
  o.skeleton.threads = 1;
  o.source = "fuzz.xyz";
  for (lsys::extract::Mode mode : {lsys::extract::Mode::Exact, lsys::extract::Mode::Compact}) {
    o.mode = mode;
    try {
      check_clean(lsys::extract::reconstruct(cloud, o).text);
    } catch (const lsys::core::InputError&) {
    }
  }
  return 0;
}
