// An E57 compressed vector of point records: the prototype's fields, and the bit-pack codec
// that decodes their bytestreams from the section's data packets.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "e57_file.hpp"
#include "e57_xml.hpp"

namespace lsys::core::io {

struct E57Field {
  enum class Kind { Integer, ScaledInteger, Float, String };
  std::string name;  // the path below the prototype, e.g. cartesianX
  Kind kind = Kind::Integer;
  long long minimum = 0, maximum = 0;           // Integer and ScaledInteger: the raw bounds
  unsigned bits = 0;                            // bits a value (0: every value is the minimum)
  double scale = 1, offset = 0;                 // ScaledInteger
  double float_minimum = 0, float_maximum = 0;  // Float: the declared bounds (0, 0 when none)
  bool single = false;                          // Float: 32 bits, not 64
};

// The prototype's fields in bytestream order (its terminal elements, depth first). Throws
// CloudError `what: ...` for an element type a record cannot hold or bounds out of order.
std::vector<E57Field> e57_fields(const XmlElement& prototype, const std::string& what);

// Values decoded so far, a column a field (Strings as 0), `count` records.
using E57Take =
    std::function<void(const std::vector<std::vector<double>>& columns, std::size_t count)>;

// Decodes `records` records of the compressed vector section at physical `offset`, handing
// them to `take` in order, a batch at a time. Throws CloudError `path: <what>: why` where the
// section or a packet is malformed, or a value lies outside its bounds.
void read_e57_records(E57Pages& pages, std::uint64_t offset, std::uint64_t records,
                      const std::vector<E57Field>& fields, const std::string& what,
                      const E57Take& take);

}  // namespace lsys::core::io
