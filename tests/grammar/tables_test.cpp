// The grammar's single lists against what reads them: the statement keywords (the lexical
// layer's "does this line start a statement"), the rule-keyed syntax errors, and the turtle
// alphabet of lsys/ir/turtle_alphabet.hpp that the grammar's turtle_symbol spells out.
#include <cctype>
#include <string>

#include <doctest/doctest.h>
#include <tao/pegtl.hpp>

#include "lsys/grammar/errors.hpp"
#include "lsys/grammar/grammar.hpp"
#include "lsys/ir/turtle_alphabet.hpp"

namespace {

namespace g = lsys::grammar;
namespace pegtl = tao::pegtl;

template <typename Rule>
bool starts_with(const std::string& text) {
  pegtl::memory_input in(text, "test");
  return pegtl::parse<Rule>(in);
}

// The rule whose failure a statement raises, as the compiler sees it.
template <typename Rule>
bool fails_at(const std::string& text) {
  pegtl::memory_input in(text, "test");
  try {
    pegtl::parse<g::statement_line, pegtl::nothing, g::control>(in);
  } catch (const g::syntax_error& e) {
    return e.failed_at<Rule>();
  }
  return false;
}

}  // namespace

TEST_CASE("grammar: every statement but a production starts with a statement keyword") {
  for (const char* st :
       {"lsystem: 1", "Lsystem: a", "define x = 1", "derivation length: 2", "axiom: F", "Axiom: F",
        "seed: 1", "angle: 30", "ignore: F", "consider: F", "module A(x)", "include \"a.lsys\"",
        "productions:", "interpretation:", "homomorphism:", "decomposition:", "maximum depth: 2",
        "endlsystem", "tropism: 0 0 -1, 0.5"}) {
    INFO(st);
    CHECK(starts_with<pegtl::seq<g::statement, pegtl::eof>>(st));
    CHECK(starts_with<g::statement_keyword>(st));
  }
  // A keyword is a whole word: a production whose module starts like one is not a statement.
  for (const char* production : {"F --> F", "defined --> F", "axioms --> F", "seed2 --> F"}) {
    INFO(production);
    CHECK_FALSE(starts_with<g::statement_keyword>(production));
  }
}

TEST_CASE("grammar: a syntax error names the rule that failed") {
  CHECK(fails_at<g::end_of_statement>("axiom: F )"));
  CHECK(fails_at<g::close_paren>("axiom: F(1"));
  CHECK(fails_at<g::arrow_required>("F G"));
  CHECK_FALSE(fails_at<g::close_paren>("axiom: F )"));
}

TEST_CASE("grammar: turtle_symbol spells exactly the non-letter symbols of the turtle alphabet") {
  // Every character: the grammar's one-character turtle symbols are the table's.
  for (int c = 1; c < 256; ++c) {
    const std::string one(1, static_cast<char>(c));
    const lsys::ir::TurtleSymbol* t = lsys::ir::find_turtle_symbol(one);
    INFO(c);
    CHECK(starts_with<pegtl::seq<g::turtle_symbol, pegtl::eof>>(one) ==
          (t != nullptr && std::isalpha(c) == 0));
  }
  // And every symbol of the table, letters and '@' names too, is one module of the grammar.
  for (const lsys::ir::TurtleSymbol& t : lsys::ir::kTurtleAlphabet) {
    const std::string name(t.name);
    INFO(name);
    CHECK(starts_with<pegtl::seq<g::symbol, pegtl::eof>>(name));
    CHECK(lsys::ir::is_turtle_name(name));
  }
  CHECK(starts_with<pegtl::seq<g::at_name, pegtl::eof>>(std::string(1, lsys::ir::kTurtlePrefix) +
                                                        "Ab"));
}

TEST_CASE("grammar: query_name spells exactly the query modules of the turtle alphabet") {
  // '?' and every character after it: a query name of the grammar is a query of the table.
  for (int c = 1; c < 256; ++c) {
    const std::string two = std::string("?") + static_cast<char>(c);
    const lsys::ir::TurtleSymbol* t = lsys::ir::find_turtle_symbol(two);
    INFO(c);
    CHECK(starts_with<pegtl::seq<g::query_name, pegtl::eof>>(two) ==
          (t != nullptr && lsys::ir::is_query(t->action)));
  }
  std::size_t queries = 0;
  for (const lsys::ir::TurtleSymbol& t : lsys::ir::kTurtleAlphabet)
    queries += lsys::ir::is_query(t.action) ? 1 : 0;
  CHECK(queries == 4);
  // A query is one module, so "?PF" is ?P then F.
  CHECK(starts_with<pegtl::seq<g::module, g::module, pegtl::eof>>("?P(1, 2, 3)F"));
  CHECK(fails_at<g::query_letter>("axiom: ?X(1, 2, 3)"));
  CHECK(fails_at<g::query_letter>("A > ? --> B"));
}
