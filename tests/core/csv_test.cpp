// csv_test.cpp — core/csv.h: quoting round-trips through the parser; malformed quoting is reported by line.
#include <catch2/catch.hpp>

#include "core/csv.h"
#include "core/error.h"

using namespace fplay;

TEST_CASE("csv: fields are quoted only when they must be", "[core]") {
  REQUIRE(core::csvField("plain") == "plain");
  REQUIRE(core::csvField("a,b") == "\"a,b\"");
  REQUIRE(core::csvField("say \"hi\"") == "\"say \"\"hi\"\"\"");
  REQUIRE(core::csvField(" padded") == "\" padded\"");
  REQUIRE(core::csvField("two\nlines") == "\"two\nlines\"");
  REQUIRE(core::csvLine({"a", "", "c"}) == "a,,c\n");
}

TEST_CASE("csv: what csvLine writes, parseCsv reads back", "[core]") {
  const std::vector<std::string> a = {"1", "x,y", "\"q\"", "", " s ", "multi\nline"}, b = {"last"};
  const std::string text = core::csvLine(a) + "\n" + core::csvLine(b);
  const auto recs = core::parseCsv(text, "t.csv");
  REQUIRE(recs.size() == 2);
  REQUIRE(recs[0].fields == a);
  REQUIRE(recs[0].line == 1);
  REQUIRE(recs[1].fields == b);
  REQUIRE(recs[1].line == 4);  // the quoted line break counts; the empty line 3 is skipped
  REQUIRE(core::parseCsv("a,b\r\nc,d", "t.csv").size() == 2);  // CRLF, no final line break
  REQUIRE(core::parseCsv("a,\n", "t.csv")[0].fields == std::vector<std::string>{"a", ""});
}

TEST_CASE("csv: a quote left open or text after a closing quote is an error naming the line", "[core]") {
  REQUIRE_THROWS_WITH(core::parseCsv("a,b\nc,\"open\nd\n", "r.csv"),
                      Catch::Contains("r.csv: line 2") && Catch::Contains("never closed"));
  REQUIRE_THROWS_WITH(core::parseCsv("ok\n\"a\"b,c\n", "r.csv"),
                      Catch::Contains("r.csv: line 2") && Catch::Contains("after a closing quote"));
  REQUIRE_THROWS_AS(core::parseCsv("\"x", "r.csv"), FileError);
}
