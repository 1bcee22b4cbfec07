// The robot picture: CoM and payload marks where the kinematics puts them, axes in metres, the case's name
// as the title, legend rows, well-formed XML; and every kind's --plot file read back the same way.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <regex>

#include <nlohmann/json.hpp>

#include "robosolve/io/svg.hpp"
#include "robosolve/problems/robot_picture.hpp"
#include "support/run.hpp"
#include "support/svg_check.hpp"

using namespace robosolve;
using Eigen::Vector2d;

namespace {

model::NumericRobot twoLinks(double payload) {
  model::NumericRobot r;
  r.joints = {{model::JointType::Revolute, 1.0, 0, 2.0, 0.5, 0, 0.1}, {model::JointType::Revolute, 0.8, 0, 1.5, 0.4, 0, 0.1}};
  r.payloadM = payload;
  return r;
}

/// The (cx, cy) of the first circle after `marker`.
Vector2d circleAfter(const std::string& svg, const std::string& marker, std::size_t from = 0) {
  const auto p = svg.find(marker, from);
  REQUIRE(p != std::string::npos);
  std::smatch m;
  const std::string rest = svg.substr(p);
  REQUIRE(std::regex_search(rest, m, std::regex("<circle cx=\"([-0-9.]+)\" cy=\"([-0-9.]+)\"")));
  return {std::stod(m[1]), std::stod(m[2])};
}

/// Every circle centre inside <g class="robot">: the joints, then the tip.
std::vector<Vector2d> robotCircles(const std::string& svg) {
  const auto a = svg.find("<g class=\"robot\">"), b = svg.find("</g>", a);
  const std::string part = svg.substr(a, b - a);
  std::vector<Vector2d> out;
  const std::regex re("<circle cx=\"([-0-9.]+)\" cy=\"([-0-9.]+)\"");
  for (auto it = std::sregex_iterator(part.begin(), part.end(), re); it != std::sregex_iterator(); ++it)
    out.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
  return out;
}

problems::PlotInput input(double payload) {
  problems::PlotInput in;
  in.robot = twoLinks(payload);
  in.q = Eigen::Vector2d(M_PI / 4, -M_PI / 6);
  in.title = "2R <arm> & \"payload\"";
  in.centresOfMass = true;
  return in;
}

}  // namespace

TEST_CASE("the inertia picture marks each link's CoM halfway along it when dc = l / 2, and the payload at the tip", "[pictures]") {
  const std::string svg = problems::robotPictureSvg(input(0.5));
  CHECK(testing::countOf(svg, "<g class=\"com\"") == 2);
  CHECK(testing::countOf(svg, "<g class=\"payload\"") == 1);
  const auto joints = robotCircles(svg);  // base joint, joint 2, tip
  REQUIRE(joints.size() == 3);
  for (int k = 0; k < 2; ++k) {
    const Vector2d com = circleAfter(svg, "<g class=\"com\" data-link=\"" + std::to_string(k + 1) + "\"");
    CHECK((com - 0.5 * (joints[k] + joints[k + 1])).norm() < 0.02);
  }
  // The payload square is centred on the tip.
  const auto p = svg.find("<g class=\"payload\">");
  std::smatch m;
  const std::string rest = svg.substr(p);
  REQUIRE(std::regex_search(rest, m, std::regex("points=\"([-0-9.]+),([-0-9.]+) ([-0-9.]+),([-0-9.]+) ([-0-9.]+),([-0-9.]+)")));
  const Vector2d centre(0.5 * (std::stod(m[1]) + std::stod(m[5])), 0.5 * (std::stod(m[2]) + std::stod(m[6])));
  CHECK((centre - joints[2]).norm() < 0.02);
}

TEST_CASE("the robot picture has the case name as its title, axes in metres, legend rows, and is well-formed XML", "[pictures]") {
  const std::string svg = problems::robotPictureSvg(input(0.5));
  const std::string escaped = "2R &lt;arm&gt; &amp; &quot;payload&quot;";
  CHECK(testing::textsOfClass(svg, "title") == std::vector<std::string>{escaped});
  CHECK_THAT(svg, Catch::Contains("<title>" + escaped + "</title>"));
  CHECK(testing::textsOfClass(svg, "axis-label") == std::vector<std::string>{"x [m]", "y [m]"});
  const auto rows = testing::textsOfClass(svg, "legend-entry");
  CHECK(std::find(rows.begin(), rows.end(), "C1..C2: link CoMs, m = (2, 1.5) kg") != rows.end());
  CHECK(std::find(rows.begin(), rows.end(), "payload at the tip, m = 0.5 kg") != rows.end());
  CHECK(testing::wellFormedXml(svg));
}

TEST_CASE("without a payload mass, or for tasks, the picture has no payload mark and tasks have no CoM marks", "[pictures]") {
  CHECK(testing::countOf(problems::robotPictureSvg(input(0.0)), "class=\"payload\"") == 0);
  problems::PlotInput tasks = input(0.5);
  tasks.centresOfMass = false;
  const std::string svg = problems::robotPictureSvg(tasks);
  CHECK(testing::countOf(svg, "class=\"com\"") == 0);
  CHECK(testing::countOf(svg, "class=\"payload\"") == 0);
}

TEST_CASE("inertia --plot of a case with a payload marks one CoM per link and the payload", "[pictures]") {
  const std::string path = testing::tempCase("payload_plot", R"({"problem": "inertia", "name": "RP arm & payload",
    "q": [0.5, 0.7], "robot": {"joints": [{"type": "R", "l": 0.5, "dc": 0.25, "m": 3, "I": 0.1},
    {"type": "P", "l": 0.3, "dc": -0.1, "m": 2, "I": 0.05}], "payload": {"m": 1}}})");
  const std::string svg = "/tmp/robosolve_payload_" + std::to_string(::getpid()) + ".svg";
  auto r = testing::runRobosolve("inertia --plot " + svg + " " + path);
  REQUIRE(r.status == 0);
  const std::string doc = testing::slurp(svg);
  CHECK(testing::countOf(doc, "<g class=\"com\"") == 2);
  CHECK(testing::countOf(doc, "<g class=\"payload\"") == 1);
  CHECK(testing::textsOfClass(doc, "title") == std::vector<std::string>{"RP arm &amp; payload"});
  CHECK(testing::wellFormedXml(doc));
  std::remove(svg.c_str());
  std::remove(path.c_str());
}

TEST_CASE("every kind's bundled --plot has the case name as title, axis labels with units, a legend, and parses as XML", "[pictures]") {
  struct Run {
    const char* command;
    const char* file;
    std::vector<const char*> units;  // in the axis labels
  };
  const std::vector<Run> runs = {
      {"inertia", "inertia/2r-vertical-numeric.json", {"x [m]", "y [m]"}},
      {"tasks", "june-2023/ex2-tasks.json", {"x [m]"}},
      {"tasks", "tasks/rpr-weighted.json", {"x [m]"}},
      {"acceleration", "redundancy/3r-acceleration.json", {"x [m]"}},
      {"pdgain --simulate", "pdgain/rp-limits.json", {"t [s]", "q(t) [rad, m]"}},
      {"constrained --simulate", "june-2023/ex4-constrained.json", {"t [s]", "x [m]", "tau [N m]", "lambda [N]"}},
      {"trajectory", "trajectory/cubic-2r-gravity.json", {"t [s]", "q [rad]", "qdot [rad/s]", "tau [N m]"}},
  };
  for (const auto& run : runs) {
    const std::string casePath = std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/" + run.file;
    const std::string svg = "/tmp/robosolve_pictures_" + std::to_string(::getpid()) + ".svg";
    std::remove(svg.c_str());
    INFO(run.command << " " << run.file);
    auto r = testing::runRobosolve(std::string(run.command) + " --plot " + svg + " " + casePath);
    REQUIRE(r.status == 0);
    const std::string doc = testing::slurp(svg);
    const std::string name = nlohmann::json::parse(testing::slurp(casePath))["name"];
    const auto titles = testing::textsOfClass(doc, "title");
    CHECK(std::find(titles.begin(), titles.end(), io::svg::escape(name)) != titles.end());
    CHECK_THAT(doc, Catch::Contains("<title>" + io::svg::escape(name) + "</title>"));
    const auto labels = testing::textsOfClass(doc, "axis-label");
    for (const char* u : run.units) CHECK(std::find(labels.begin(), labels.end(), u) != labels.end());
    CHECK(!testing::textsOfClass(doc, "legend-entry").empty());
    CHECK(testing::wellFormedXml(doc));
    std::remove(svg.c_str());
  }
}
