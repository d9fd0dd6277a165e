// lsys compare: two skeletons (node_id,parent_id,x,y,z,radius), metrics as JSON.
#include <iostream>

#include "commands.hpp"
#include "lsys/skeleton/compare.hpp"
#include "lsys/skeleton/skeleton.hpp"

namespace lsys::cli {

int run_compare(const CompareCommand& c) {
  skeleton::Skeleton truth = skeleton::read_csv(c.truth);
  skeleton::Skeleton other = skeleton::read_csv(c.other);
  std::cout << skeleton::to_json(skeleton::compare(truth, other, c.tolerance, c.min_diameter, c.radii)) << "\n";
  return kOk;
}

}  // namespace lsys::cli
