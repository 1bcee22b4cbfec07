#include <catch2/catch.hpp>

#include <filesystem>

#include "robosolve/io/format.hpp"
#include "robosolve/io/latex.hpp"
#include "robosolve/io/report.hpp"
#include "support/run.hpp"

using namespace robosolve;
using core::ex;

namespace {

// The characters TeX reads specially, found where they are not allowed: in text mode any of
// > < | _ ^ # & ~ (OT1 prints > as an inverted question mark), % except a comment at a line start,
// and # or an unbalanced $ anywhere. A small mode tracker: $...$, \[...\], align*/pmatrix/array, \text{}.
std::vector<std::string> rawSpecials(const std::string& tex) {
  std::vector<std::string> bad;
  struct Mode {
    bool math;
    int depth;  // braces opened in this mode
    std::string end;  // what closes it ("$", "\\]", "\\end{align*}", "}" for \text)
  };
  std::vector<Mode> stack = {{false, 0, ""}};
  auto where = [&](size_t i) { return tex.substr(i >= 20 ? i - 20 : 0, 40); };
  for (size_t i = 0; i < tex.size(); ++i) {
    char c = tex[i];
    Mode& m = stack.back();
    if (c == '%') {
      if (i > 0 && tex[i - 1] != '\n') bad.push_back("% inside a line: " + where(i));
      while (i < tex.size() && tex[i] != '\n') ++i;
      continue;
    }
    if (c == '\\') {
      size_t j = i + 1;
      while (j < tex.size() && std::isalpha(static_cast<unsigned char>(tex[j]))) ++j;
      std::string cmd = j == i + 1 ? tex.substr(i + 1, 1) : tex.substr(i + 1, j - i - 1);
      if (j == i + 1) j = i + 2;
      if (!m.math && cmd == "[") stack.push_back({true, 0, "\\]"});
      else if (m.math && cmd == "]" && m.end == "\\]") stack.pop_back();
      else if (cmd == "begin" && tex.compare(j, 8, "{align*}") == 0) stack.push_back({true, 0, "align"});
      else if (cmd == "end" && tex.compare(j, 8, "{align*}") == 0 && m.end == "align") stack.pop_back();
      else if (m.math && cmd == "text" && j < tex.size() && tex[j] == '{') {
        stack.push_back({false, 0, "}"});
        ++j;
      }
      i = j - 1;
      continue;
    }
    if (c == '$') {
      if (m.math && m.end == "$") stack.pop_back();
      else if (!m.math) stack.push_back({true, 0, "$"});
      else bad.push_back("$ in display math: " + where(i));
      continue;
    }
    if (c == '{') ++m.depth;
    if (c == '}') {
      if (m.depth == 0 && m.end == "}") stack.pop_back();
      else --m.depth;
      continue;
    }
    if (c == '#') bad.push_back("# unescaped: " + where(i));
    if (!m.math && std::string("><|_^&~").find(c) != std::string::npos)
      bad.push_back(std::string(1, c) + " in text: " + where(i));
  }
  if (stack.size() != 1) bad.push_back("unclosed math at the end");
  return bad;
}

std::string allCasesLatex(const std::string& flags) {
  std::string files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases"))
    if (e.path().extension() == ".json") files += " '" + e.path().string() + "'";
  return testing::runRobosolve("solve " + flags + files).out;
}

}  // namespace

TEST_CASE("notes' ASCII mathematics is written as LaTeX mathematics", "[latex]") {
  CHECK(io::latexProse("K_P,min > alpha >= ||dg/dq|| for all q") ==
        "$K_{P,\\min} > \\alpha \\geq \\lVert dg/dq\\rVert$ for all $q$");
  CHECK(io::latexProse("qdot = pinv(J_e) v_e") == "$\\dot{q} = J_{e}^{\\#} v_{e}$");
  CHECK(io::latexProse("qdot = pinv(J W) v") == "$\\dot{q} = (J W)^{\\#} v$");
  CHECK(io::latexProse("[A; D]^-1 = [E F]").find("[E\\; F]") != std::string::npos);  // blocks side by side, not EF
  CHECK(io::latexProse("qdot = pinv_W(J) v") == "$\\dot{q} = J_{W}^{\\#} v$");
  CHECK(io::latexProse("|w_t| <= 1") == "$|w_{t}| \\leq 1$");
  CHECK(io::latexProse("T = 1/2 qdot^T M(q) qdot") == "$T = 1/2 \\dot{q}^{T} M(q) \\dot{q}$");
  CHECK(io::latexProse("J_{phi+elbow} P_1") == "$J_{\\phi+\\mathrm{elbow}} P_{1}$");
  CHECK(io::latexProse("unknown: m1, dc1, I1") == "unknown: $m_{1}$, $d_{c1}$, $I_{1}$");
  CHECK(io::latexProse("rank tolerance 1.58e-09") == "rank tolerance 1.58e-09");
  CHECK(io::latexProse("e = 1.58e-09") == "$e = 1.58 \\cdot 10^{-9}$");
  CHECK(io::latexProse("10 x 3: full column rank, a is minimal") == "$10 \\times 3$: full column rank, a is minimal");
  CHECK(io::latexProse("tau = Y a") == "$\\tau = Y a$");
  CHECK(io::latexProse("Slotine-Li form, 20 rad/s") == "Slotine-Li form, 20 rad/s");
  CHECK(io::latexProse("q = (pi/3, q2)") == "$q = (\\pi/3,\\allowbreak q_{2})$");
  CHECK(io::latexProse("no \"gravity\"") == "no ``gravity''");
}

TEST_CASE("labels are mathematics with their words in \\text", "[latex]") {
  CHECK(io::latexMath("alpha attained at q") == "\\alpha\\text{ attained at }q");
  CHECK(io::latexMath("certified upper bound") == "\\text{certified upper bound}");
  CHECK(io::latexMath("M_dh(theta) = T^T M(T theta) T") == "M_{dh}(\\theta) = T^{T} M(T \\theta) T");
  CHECK(io::latexMath("T^-1 (theta = T^-1 q)") == "T^{-1} (\\theta = T^{-1} q)");
  CHECK(io::latexMath("qdd_d = F vdot_d") == "\\ddot{q}_{d} = F \\dot{v}_{d}");
}

TEST_CASE("no character special to TeX reaches text mode unescaped", "[latex]") {
  for (const std::string s : {"a > b < c | d _ e ^ f # g % h & i ~ j \\ k { l } $ m", "100% of #1 & co ~ \\x",
                              "joints: 1 > 0", "||e||: e = (e_e; e_t)", "x^", "cos|sin(...)", "p_x,d(t): quintic"}) {
    INFO(s);
    CHECK(rawSpecials(io::latexProse(s)).empty());
    CHECK(rawSpecials("\\[" + io::latexMath(s) + "\\]").empty());
  }
  std::string all = allCasesLatex("--steps --dynamics --latex");
  REQUIRE(all.size() > 10000);
  std::vector<std::string> bad = rawSpecials(all);
  for (size_t k = 0; k < std::min<size_t>(bad.size(), 10); ++k) WARN(bad[k]);
  CHECK(bad.empty());
}

TEST_CASE("a long sum is broken between its terms into lines that fit", "[latex]") {
  ex sum = 0;
  for (int i = 1; i <= 40; ++i) sum += core::sym("m" + std::to_string(i)) * core::sym("l" + std::to_string(i));
  std::string tex = io::formatLatex(sum);
  REQUIRE(io::latexWidth(tex) > 600);
  std::vector<std::string> lines = io::latexLines(tex, 300);
  CHECK(lines.size() >= 3);
  std::string joined;
  for (const auto& l : lines) {
    CHECK(io::latexWidth(l) <= 300);
    joined += (joined.empty() ? "" : " ") + (l.rfind("{}", 0) == 0 ? l.substr(2) : l);
  }
  CHECK(joined == tex);
  // never inside braces: the terms of a fraction stay together
  CHECK(io::latexTerms("\\frac{a + b}{c - d} + e").size() == 2);
  CHECK(io::latexTerms("\\left|a + b\\right| - c").size() == 2);
}

TEST_CASE("matrices beyond 10 columns are arrays and too wide ones print entry by entry", "[latex]") {
  io::Report r;
  r.problem = "test";
  r.add("Wide", io::Item{"/J", "J", io::Value::numberMatrix(Eigen::MatrixXd::Ones(2, 12)), true, ""});
  io::PrintOptions integers;
  integers.precision = 0;
  std::string wide = io::toLatex(r, integers);
  CHECK(wide.find("\\begin{array}{@{}*{12}{c}@{}}") != std::string::npos);
  CHECK(wide.find("pmatrix") == std::string::npos);
  io::Report s;
  std::vector<ex> cells;
  for (int i = 0; i < 9; ++i) {
    ex e = 0;
    for (int k = 1; k <= 12; ++k) e += core::sym("m" + std::to_string(k)) * core::sym("d" + std::to_string(i + k));
    cells.push_back(e);
  }
  s.add("Long", io::Item{"/M", "M(q)", io::Value::exprMatrix(3, 3, cells, true), false, ""});
  std::string long_ = io::toLatex(s, io::PrintOptions{});
  CHECK(long_.find("\\bigl[M\\bigr]_{2,1} &=") != std::string::npos);
  CHECK(long_.find("\\bigl[M\\bigr]_{1,2}") == std::string::npos);  // symmetric: the lower half
  CHECK(long_.find("\\begin{align*}") != std::string::npos);
}

TEST_CASE("the snippet names its package and --latex-document is a whole document", "[latex][cli]") {
  const std::string ex1 = std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/june-2023/ex1-inertia.json";
  auto snippet = testing::runRobosolve("inertia --latex " + ex1);
  CHECK(snippet.status == 0);
  CHECK(snippet.out.find("% needs \\usepackage{amsmath}") != std::string::npos);
  CHECK(snippet.out.find("\\documentclass") == std::string::npos);
  auto doc = testing::runRobosolve("solve --latex-document " + ex1);
  CHECK(doc.status == 0);
  CHECK(doc.out.rfind("\\documentclass{article}\n\\usepackage[T1,OT1]{fontenc}\n\\usepackage{amsmath}\n", 0) == 0);
  CHECK(doc.out.find("\\title{June 2023, Exercise 1: 4R planar robot in absolute coordinates}") != std::string::npos);
  CHECK(doc.out.find(snippet.out) != std::string::npos);
  CHECK(doc.out.size() > snippet.out.size());
  CHECK(doc.out.substr(doc.out.size() - 15) == "\\end{document}\n");
  CHECK(testing::runRobosolve("inertia --latex --latex-document " + ex1).status == 2);
}

TEST_CASE("letters outside ASCII in prose reach pdflatex as commands it knows", "[latex][hardening]") {
  // "Robot μ" stopped pdflatex: Unicode character μ (U+03BC) not set up for use with LaTeX
  CHECK(io::latexProse("Robot μ") == "Robot \\ensuremath{\\mu}");
  CHECK(io::latexProse("Ω and ω, θ2") == "\\ensuremath{\\Omega} and \\ensuremath{\\omega}, \\ensuremath{\\theta}2");
  CHECK(io::latexProse("arm é") == "arm é");  // Latin-1: utf8 inputenc has them
  CHECK(io::latexProse("arm 中 ✓") == "arm [U+4E2D] [U+2713]");
  // the Latin-1 letters OT1 has no glyph for are set in T1 (the document loads it beside OT1)
  CHECK(io::latexProse("Þórunn") == "{\\fontencoding{T1}\\selectfont\\TH}órunn");
}
