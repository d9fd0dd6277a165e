// The XML section of an E57 file as a tree of elements (parsed with expat), and the E57
// element types read from it: Integer, ScaledInteger and Float values, and the `type`
// attribute that says which an element is.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lsys::core::io {

struct XmlElement {
  std::string name;  // as written, with any namespace prefix
  std::vector<std::pair<std::string, std::string>> attributes;
  std::string text;  // character data directly inside, CDATA included
  std::vector<XmlElement> children;
  unsigned long line = 0;

  const std::string* attribute(std::string_view key) const;
  const XmlElement* child(std::string_view child_name) const;
  // The E57 type: the `type` attribute ("" when there is none).
  std::string_view type() const;
};

// Parses a whole document. Throws CloudError `what: XML line L, column C: why` where it is not
// well-formed, or nests deeper than kMaxXmlDepth.
XmlElement parse_xml(std::string_view text, const std::string& what);
constexpr unsigned kMaxXmlDepth = 64;

// An element's number: an Integer's or Float's text, or a ScaledInteger's raw text times its
// `scale` plus its `offset` (an empty element is 0). Throws CloudError `what: element <name>
// (XML line L): why` where the text or an attribute is not a number.
double e57_number(const XmlElement& e, const std::string& what);
// A number attribute, or `otherwise` when it is absent.
double e57_attribute(const XmlElement& e, std::string_view key, double otherwise,
                     const std::string& what);
// An integer attribute (minimum, maximum, fileOffset, recordCount), exactly, or `otherwise`
// when it is absent.
long long e57_integer_attribute(const XmlElement& e, std::string_view key, long long otherwise,
                                const std::string& what);
// The child's number, or `otherwise` when there is no such child.
double e57_child_number(const XmlElement& e, std::string_view child, double otherwise,
                        const std::string& what);

}  // namespace lsys::core::io
