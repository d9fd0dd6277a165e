// The turtle alphabet, once: every module the turtle interprets, answers (the query modules
// of environmentally-sensitive L-systems) or the rewriter treats specially, with what it does.
// The compiler's checks and lowering, the turtle and the extractor read this table. The
// grammar (which includes nothing of ours) spells the one-character symbols as its PEGTL rule
// `turtle_symbol` and the query names as `query_name`; tests/grammar proves that the rules
// accept exactly the non-letter symbols of this table.
#pragma once

#include <cstdint>
#include <string_view>

namespace lsys::ir {

enum class TurtleAction : std::uint8_t {
  Draw,            // F, G: a step that draws a segment
  Move,            // f, g: a step without drawing
  TurnLeft,        // +: around U
  TurnRight,       // -
  PitchDown,       // &: around L
  PitchUp,         // ^
  RollLeft,        // \: around H
  RollRight,       // /
  TurnAround,      // |: 180 degrees around U
  RollHorizontal,  // $: L made horizontal
  Push,            // [: starts a branch
  Pop,             // ]: ends it
  Width,           // !
  Colour,          // ;
  NextColour,      // '
  PolygonStart,    // {
  PolygonVertex,   // .
  PolygonEnd,      // }
  Leaf,            // ~: the predefined leaf
  Sphere,          // @O
  Cut,             // %: the rewriter drops the rest of the branch; the turtle never sees it
  QueryPosition,   // ?P: answered with the turtle's position before each step
  QueryHeading,    // ?H: with its heading
  QueryLeft,       // ?L: with its left vector
  QueryUp,         // ?U: with its up vector
};

struct TurtleSymbol {
  std::string_view name;
  TurtleAction action;
  // Structural symbols ('[', ']', '%') shape the string itself: they take no parameters.
  bool structural;
};

inline constexpr TurtleSymbol kTurtleAlphabet[] = {
    {"F", TurtleAction::Draw, false},
    {"G", TurtleAction::Draw, false},
    {"f", TurtleAction::Move, false},
    {"g", TurtleAction::Move, false},
    {"+", TurtleAction::TurnLeft, false},
    {"-", TurtleAction::TurnRight, false},
    {"&", TurtleAction::PitchDown, false},
    {"^", TurtleAction::PitchUp, false},
    {"\\", TurtleAction::RollLeft, false},
    {"/", TurtleAction::RollRight, false},
    {"|", TurtleAction::TurnAround, false},
    {"$", TurtleAction::RollHorizontal, false},
    {"[", TurtleAction::Push, true},
    {"]", TurtleAction::Pop, true},
    {"!", TurtleAction::Width, false},
    {";", TurtleAction::Colour, false},
    {"'", TurtleAction::NextColour, false},
    {"{", TurtleAction::PolygonStart, false},
    {".", TurtleAction::PolygonVertex, false},
    {"}", TurtleAction::PolygonEnd, false},
    {"~", TurtleAction::Leaf, false},
    {"@O", TurtleAction::Sphere, false},
    {"%", TurtleAction::Cut, true},
    {"?P", TurtleAction::QueryPosition, false},
    {"?H", TurtleAction::QueryHeading, false},
    {"?L", TurtleAction::QueryLeft, false},
    {"?U", TurtleAction::QueryUp, false},
};

// A query module's parameters are the x, y and z of the vector that answers it.
inline constexpr std::uint32_t kQueryArity = 3;

constexpr bool is_query(TurtleAction action) {
  return action == TurtleAction::QueryPosition || action == TurtleAction::QueryHeading ||
         action == TurtleAction::QueryLeft || action == TurtleAction::QueryUp;
}

// Names that start with '@' belong to the turtle (cpfg's @O, @o, @c, ...), whether it draws
// them or not: they cannot be declared and take any number of parameters.
inline constexpr char kTurtlePrefix = '@';

// The entry of a symbol, or null when the turtle has none for it.
constexpr const TurtleSymbol* find_turtle_symbol(std::string_view name) {
  for (const TurtleSymbol& s : kTurtleAlphabet)
    if (s.name == name) return &s;
  return nullptr;
}

// The name of the symbol of an action (the first one, for F/G and f/g).
constexpr std::string_view turtle_name(TurtleAction action) {
  for (const TurtleSymbol& s : kTurtleAlphabet)
    if (s.action == action) return s.name;
  return {};
}

// Whether a module name belongs to the turtle's alphabet (the table or the '@' names).
constexpr bool is_turtle_name(std::string_view name) {
  return find_turtle_symbol(name) != nullptr || (!name.empty() && name[0] == kTurtlePrefix);
}

}  // namespace lsys::ir
