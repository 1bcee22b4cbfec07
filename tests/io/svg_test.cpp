// The SVG writer: escaping of free text, the legend's corner, the axis labels' classes and places.
#include <catch2/catch.hpp>

#include <regex>

#include "robosolve/io/svg.hpp"
#include "support/svg_check.hpp"

using namespace robosolve;
namespace svg = io::svg;

TEST_CASE("escape makes any case name safe inside SVG text and attributes", "[pictures]") {
  CHECK(svg::escape("a<b & \"c\" 'd'") == "a&lt;b &amp; &quot;c&quot; &apos;d&apos;");
  CHECK(svg::escape(std::string("tab\there\x01!")) == "tab\\there\\x01!");  // control characters are not XML: escaped
  CHECK(svg::escape("Ø ü") == "Ø ü");                                  // UTF-8 passes through
  svg::Canvas c(300, 200);
  c.setDocumentTitle("x < y");
  c.axes({"t [s]", "q [rad]", "\"case\" & <name>", 5, 5, true});
  const std::string s = c.str();
  CHECK_THAT(s, Catch::Contains("<title>x &lt; y</title>"));
  CHECK(testing::wellFormedXml(s));
}

TEST_CASE("axes label both axes (class axis-label) and put the title above the plot (class title)", "[pictures]") {
  svg::Canvas c(400, 300);
  svg::Margins margins;
  margins.left = 80;
  c.setView(0, 2, -0.001, 0.001, margins);
  c.axes({"t [s]", "lambda [N]", "lambda(t)", 6, 5, true});
  const std::string s = c.str();
  CHECK(testing::textsOfClass(s, "axis-label") == std::vector<std::string>{"t [s]", "lambda [N]"});
  CHECK(testing::textsOfClass(s, "title") == std::vector<std::string>{"lambda(t)"});
  // The rotated y label lies left of the widest tick label ("-0.0010", right-aligned at left - 8 = 72).
  std::smatch m;
  REQUIRE(std::regex_search(s, m, std::regex("<text class=\"axis-label\" x=\"([0-9.]+)\"[^>]*rotate")));
  const double x = std::stod(m[1]);
  CHECK(x <= 72 - svg::textWidth("-0.0010", 11) - 4);
  CHECK(x >= 12);
}

TEST_CASE("the legend takes the corner of the plot area that the curves leave free", "[pictures]") {
  svg::Canvas c(400, 300);
  c.setView(0, 1, 0, 1);
  // A curve along the top edge from the middle to the right, and down the right edge: both right corners are taken.
  c.polyline({{0.5, 0.98}, {0.98, 0.98}, {0.98, 0.02}});
  c.legend({{svg::Style{}, "q1 [rad]"}});
  const std::string s = c.str();
  CHECK(testing::textsOfClass(s, "legend-entry") == std::vector<std::string>{"q1 [rad]"});
  std::smatch m;
  REQUIRE(std::regex_search(s, m, std::regex("<g class=\"legend\">\n<rect x=\"([0-9.]+)\" y=\"([0-9.]+)\"")));
  CHECK(std::stod(m[1]) < 200);  // the left half
  CHECK(std::stod(m[2]) < 150);  // the top half: top-left is the first free corner
}
