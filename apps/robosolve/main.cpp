// robosolve: the command line. It only parses arguments, calls the library and prints.
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/solve.hpp"

namespace {

using namespace robosolve;

struct Output {
  bool json = false, latex = false;
  io::PrintOptions print;
};

// Solves every case of every file; prints results to stdout and one line per error to stderr.
int run(const std::vector<std::string>& files, const std::string& kind, const problems::SolveOptions& opt,
        const Output& out) {
  int status = 0;
  nlohmann::json all = nlohmann::json::array();
  bool first = true;
  for (const auto& path : files) {
    try {
      io::CaseFile file = io::loadCaseFile(path);
      for (const io::Node& root : io::casesOf(file)) {
        try {
          io::Report rep = problems::solveCase(root, kind, opt);
          rep.source = root.path().empty() ? path : path + root.path();
          if (out.json) {
            all.push_back(io::toJson(rep));
          } else {
            if (!first) std::cout << "\n";
            std::cout << (out.latex ? io::toLatex(rep, out.print) : io::toText(rep, out.print));
          }
          first = false;
        } catch (const InputError& e) {
          std::cerr << path << ": " << e.what() << "\n";
          if (out.json) all.push_back({{"source", path + root.path()}, {"error", e.what()}});
          status = static_cast<int>(ExitCode::BadInput);
        } catch (const UnsolvableError& e) {
          std::cerr << path << ": " << (root.path().empty() ? "" : root.path() + ": ") << e.what() << "\n";
          if (out.json) all.push_back({{"source", path + root.path()}, {"error", e.what()}});
          status = static_cast<int>(ExitCode::BadInput);
        } catch (const std::exception& e) {  // anything the algebra refuses (a division by zero, ...)
          std::string msg = std::string("cannot solve this case: ") + e.what();
          if (auto nl = msg.find('\n'); nl != std::string::npos) msg.resize(nl);
          std::cerr << path << ": " << (root.path().empty() ? "" : root.path() + ": ") << msg << "\n";
          if (out.json) all.push_back({{"source", path + root.path()}, {"error", msg}});
          status = static_cast<int>(ExitCode::BadInput);
        }
      }
    } catch (const InputError& e) {
      std::cerr << path << ": " << e.what() << "\n";
      if (out.json) all.push_back({{"source", path}, {"error", e.what()}});
      status = static_cast<int>(ExitCode::BadInput);
    }
  }
  if (out.json) std::cout << (all.size() == 1 ? all[0] : all).dump(2) << "\n";
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"robosolve: Robotics 2 exam problems (robot dynamics and control) from JSON case files"};
  app.set_version_flag("--version", std::string("robosolve ") + ROBOSOLVE_VERSION);
  app.require_subcommand(1);

  std::vector<std::string> files;
  problems::SolveOptions opt;
  Output out;
  std::string notation = "exam";
  auto common = [&](CLI::App* sub) {
    sub->add_option("cases", files, "case files (JSON: one case or an array of cases)")->required();
    sub->add_flag("--json", out.json, "JSON output: one object per case (an array for several)");
    sub->add_flag("--latex", out.latex, "LaTeX output, ready to paste into a report");
    sub->add_option("--precision", out.print.precision, "decimals of printed numbers")->check(CLI::Range(0, 17));
    sub->add_option("--notation", notation, "exam (c1, s12, c_{2-1}) or full (cos(q1), ...)")
        ->check(CLI::IsMember({"exam", "full"}));
  };
  auto steps = [&](CLI::App* sub) { sub->add_flag("--steps", opt.steps, "show the derivation, step by step"); };

  auto* inertia = app.add_subcommand("inertia", "inertia matrix M(q), kinetic energy, DH coordinates, c, S, g");
  common(inertia);
  steps(inertia);
  inertia->add_flag("--dynamics", opt.dynamics, "also c(q, qdot), S(q, qdot) and g(q)");
  inertia->add_option("--plot", opt.plot, "draw the robot at q into this SVG file");

  auto* tasks = app.add_subcommand("tasks", "joint-velocity redundancy resolution: pseudoinverse, stacking, task priority");
  common(tasks);
  steps(tasks);
  tasks->add_option("--plot", opt.plot, "draw the robot at q with the task velocities into this SVG file");
  tasks->add_option("--plot-scheme", opt.plotScheme, "with --plot: also draw the velocities that this scheme yields");

  auto* pdgain = app.add_subcommand("pdgain", "PD + gravity compensation: g(q), alpha >= ||dg/dq||, minimum K_P");
  common(pdgain);
  pdgain->add_flag("--simulate", opt.simulate, "simulate the closed loop from the case's q0 (needs kp, kd)");
  pdgain->add_option("--plot", opt.plot, "with --simulate: plot q(t) against qd into this SVG file");
  pdgain->add_option("--csv", opt.csv, "with --simulate: write t, q(t) into this CSV file");

  auto* solve = app.add_subcommand("solve", "solve case files of any problem kind (batch)");
  common(solve);
  steps(solve);
  solve->add_flag("--dynamics", opt.dynamics, "inertia cases: also c(q, qdot), S(q, qdot) and g(q)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return static_cast<int>(ExitCode::BadCommandLine);
  }
  if (out.json && out.latex) {
    std::cerr << "robosolve: choose one of --json and --latex\n";
    return static_cast<int>(ExitCode::BadCommandLine);
  }
  out.print.fullNotation = notation == "full";
  std::string kind = app.got_subcommand(solve) ? "" : app.get_subcommands().front()->get_name();
  return run(files, kind, opt, out);
}
