// The E57 XML section through expat: a tree of elements, and the numbers E57 writes in it.
#include "e57_xml.hpp"

#include <expat.h>

#include <charconv>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "readers.hpp"

namespace lsys::core::io {
namespace {

struct Builder {
  XML_Parser parser;
  std::vector<XmlElement*> open;
  XmlElement root;
  bool has_root = false;
  std::string error;
};

void start(void* data, const XML_Char* name, const XML_Char** attributes) {
  auto& b = *static_cast<Builder*>(data);
  if (b.open.size() >= kMaxXmlDepth) {
    b.error = fmt::format("elements nest deeper than {}", kMaxXmlDepth);
    XML_StopParser(b.parser, XML_FALSE);
    return;
  }
  XmlElement* e;
  if (b.open.empty()) {
    b.has_root = true;
    e = &b.root;
  } else {
    e = &b.open.back()->children.emplace_back();
  }
  e->name = name;
  e->line = XML_GetCurrentLineNumber(b.parser);
  for (const XML_Char** a = attributes; *a != nullptr; a += 2)
    e->attributes.emplace_back(a[0], a[1]);
  b.open.push_back(e);
}

void end(void* data, const XML_Char*) {
  static_cast<Builder*>(data)->open.pop_back();
}

void characters(void* data, const XML_Char* text, int length) {
  auto& b = *static_cast<Builder*>(data);
  if (!b.open.empty()) b.open.back()->text.append(text, static_cast<std::size_t>(length));
}

std::string_view trimmed(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

[[noreturn]] void not_a_number(const XmlElement& e, std::string_view what_is, std::string_view text,
                               const std::string& what) {
  fail(fmt::format("{}: element <{}> (XML line {}): {} '{}' is not a number", what, e.name, e.line,
                   what_is, text.substr(0, 40)));
}

double number(const XmlElement& e, std::string_view what_is, std::string_view text,
              const std::string& what) {
  text = trimmed(text);
  if (text.empty()) return 0;
  double v = 0;
  const char* end = parse_number(text.data(), text.data() + text.size(), v);
  if (end != text.data() + text.size() || !std::isfinite(v)) not_a_number(e, what_is, text, what);
  return v;
}

}  // namespace

const std::string* XmlElement::attribute(std::string_view key) const {
  for (const auto& [k, v] : attributes)
    if (k == key) return &v;
  return nullptr;
}

const XmlElement* XmlElement::child(std::string_view child_name) const {
  for (const XmlElement& c : children)
    if (c.name == child_name) return &c;
  return nullptr;
}

std::string_view XmlElement::type() const {
  const std::string* t = attribute("type");
  return t ? std::string_view(*t) : std::string_view();
}

XmlElement parse_xml(std::string_view text, const std::string& what) {
  Builder b;
  b.parser = XML_ParserCreate(nullptr);
  if (b.parser == nullptr) fail(fmt::format("{}: XML: out of memory", what));
  XML_SetUserData(b.parser, &b);
  XML_SetElementHandler(b.parser, start, end);
  XML_SetCharacterDataHandler(b.parser, characters);
  bool ok = true;
  constexpr std::size_t kPiece = std::size_t{1} << 30;  // expat takes an int length
  for (std::size_t at = 0; ok && at < text.size(); at += kPiece) {
    const std::size_t n = std::min(kPiece, text.size() - at);
    ok = XML_Parse(b.parser, text.data() + at, static_cast<int>(n), XML_FALSE) == XML_STATUS_OK;
  }
  if (ok) ok = XML_Parse(b.parser, nullptr, 0, XML_TRUE) == XML_STATUS_OK;
  std::string message;
  if (!ok) {
    message =
        fmt::format("{}: XML line {}, column {}: {}", what, XML_GetCurrentLineNumber(b.parser),
                    XML_GetCurrentColumnNumber(b.parser) + 1,
                    b.error.empty() ? XML_ErrorString(XML_GetErrorCode(b.parser)) : b.error);
  }
  XML_ParserFree(b.parser);
  if (!ok) fail(message);
  if (!b.has_root) fail(fmt::format("{}: XML: no root element", what));
  return std::move(b.root);
}

double e57_number(const XmlElement& e, const std::string& what) {
  const double v = number(e, "value", e.text, what);
  if (e.type() != "ScaledInteger") return v;
  return v * e57_attribute(e, "scale", 1, what) + e57_attribute(e, "offset", 0, what);
}

double e57_attribute(const XmlElement& e, std::string_view key, double otherwise,
                     const std::string& what) {
  const std::string* a = e.attribute(key);
  return a ? number(e, fmt::format("attribute {}", key), *a, what) : otherwise;
}

long long e57_integer_attribute(const XmlElement& e, std::string_view key, long long otherwise,
                                const std::string& what) {
  const std::string* a = e.attribute(key);
  if (a == nullptr) return otherwise;
  std::string_view text = trimmed(*a);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  long long v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty())
    not_a_number(e, fmt::format("attribute {}", key), *a, what);
  return v;
}

double e57_child_number(const XmlElement& e, std::string_view child, double otherwise,
                        const std::string& what) {
  const XmlElement* c = e.child(child);
  return c ? e57_number(*c, what) : otherwise;
}

}  // namespace lsys::core::io
