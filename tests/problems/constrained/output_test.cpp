// The command line's files: --csv (every sample, read back and checked), --plot (the SVG panels), --simulate.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

#include "support/run.hpp"

using namespace robosolve;

namespace {
const std::string kSeed = std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/june-2023/ex4-constrained.json";
}

TEST_CASE("the CSV of --csv holds t, q, qdot, qdd, tau, lambda, y_d, y for every sample, and the samples satisfy the checks",
          "[constrained]") {
  const std::string csv = "/tmp/robosolve_constrained_" + std::to_string(::getpid()) + ".csv";
  auto r = testing::runRobosolve("constrained --csv " + csv + " " + kSeed);
  REQUIRE(r.status == 0);
  std::istringstream in(testing::slurp(csv));
  std::string line;
  std::getline(in, line);
  CHECK(line == "t,q1,q2,dq1,dq2,ddq1,ddq2,tau1,tau2,lambda1,y_d,y");
  int rows = 0;
  double maxLambda = 0, maxTrack = 0, maxH = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::istringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) v.push_back(std::stod(cell));
    REQUIRE(v.size() == 12);
    maxLambda = std::max(maxLambda, std::fabs(v[9]));
    maxTrack = std::max(maxTrack, std::fabs(v[11] - v[10]));
    maxH = std::max(maxH, std::fabs(std::cos(v[1]) + std::cos(v[1] + v[2])));  // the guide x = c1 + c12 = 0
    ++rows;
  }
  CHECK(rows == 2001);
  CHECK(maxLambda < 1e-6);
  CHECK(maxTrack < 1e-6);
  CHECK(maxH < 1e-9);
  std::remove(csv.c_str());
}

TEST_CASE("the SVG of --plot draws the robot with the guide and the time plots of p_d, vdot_d, lambda and tau", "[constrained]") {
  const std::string svg = "/tmp/robosolve_constrained_" + std::to_string(::getpid()) + ".svg";
  auto r = testing::runRobosolve("constrained --plot " + svg + " " + kSeed);
  REQUIRE(r.status == 0);
  const std::string s = testing::slurp(svg);
  CHECK(s.rfind("<?xml", 0) == 0);
  for (const char* title : {"the robot at t = 0", "p_y,d(t)", "vdot_d(t)", "lambda(t)", "tau(t)"})
    CHECK(s.find(title) != std::string::npos);
  CHECK(r.out.find("plot written to " + svg) != std::string::npos);
  std::remove(svg.c_str());
}

TEST_CASE("the flag --simulate runs one period at dt = 1e-3 for a case without a simulate block", "[constrained]") {
  const std::string path = testing::tempCase("constrained_nosim", R"J({"problem": "constrained",
    "robot": {"joints": [{"l": 1, "dc": 0.5, "m": 1, "I": 0.1}, {"l": 1, "dc": 0.5, "m": 1, "I": 0.1}], "gravity": [0, -9.81]},
    "constraint": {"link": 2, "axis": "x", "value": 0.2},
    "trajectory": {"type": "quintic-cycle", "axis": "y", "from": 0.9, "to": 1.3, "period": 0.8}, "q": [0.5, 2.1]})J");
  auto plain = testing::runRobosolve("constrained --json " + path);
  REQUIRE(plain.status == 0);
  CHECK(plain.out.find("simulation") == std::string::npos);
  auto r = testing::runRobosolve("constrained --simulate --json " + path);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("\"samples\": 801") != std::string::npos);
}
