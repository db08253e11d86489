// `costate verify --direct OUTDIR` (method.md section 7; run/verify.hpp CheckDirect): loads the
// folder, solves the direct transcription on the same mesh with Ipopt (from the solve's states
// and controls, or from the model's guess with --start guess) and compares the objectives and the
// costates with the multipliers. Writes OUTDIR/verify_direct.json and OUTDIR/direct_solution.csv.
// Exit codes: 0 passed, 1 a difference above its threshold or Ipopt did not converge, 2 bad input
// (missing files, unknown names, an unavailable linear solver, a build without Ipopt).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "arguments.hpp"
#include "commands.hpp"
#include "costate/did_you_mean.hpp"
#include "costate/errors.hpp"
#include "costate/run/json_writer.hpp"
#include "costate/run/output.hpp"
#include "costate/run/verify.hpp"

namespace costate::cli {

namespace fs = std::filesystem;

namespace {

struct DirectArgs {
  std::string outdir;
  std::string start = "solution";  // or "guess"
  double tol = 1e-10;
  int max_iterations = 3000;
  std::string hessian = "exact";
  std::string linear_solver = "mumps";
  double threshold = 1e-6;           // relative objective gap
  double costate_threshold = 1e-3;   // largest costate difference relative to the costate's size
  LoadOptions load;  // --model, --data, --interpolation, --cache
  bool quiet = false;
};

DirectArgs ParseArgs(const std::vector<std::string>& args) {
  DirectArgs a;
  const std::vector<std::string> known = {"--direct", "--start", "--tol", "--max-iterations", "--hessian", "--linear-solver",
                                          "--threshold", "--costate-threshold", "--model", "--data", "--interpolation",
                                          "--cache", "--quiet"};
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw InputError("option " + arg + " needs a value");
      return args[++i];
    };
    if (arg == "--direct") {
      a.outdir = value();
    } else if (arg == "--start") {
      a.start = value();
      if (a.start != "solution" && a.start != "guess") throw InputError("--start must be solution or guess, got '" + a.start + "'");
    } else if (arg == "--tol") {
      a.tol = ParseNumber(value(), "--tol");
      if (!(a.tol > 0)) throw InputError("--tol must be positive");
    } else if (arg == "--max-iterations") {
      const double k = ParseNumber(value(), "--max-iterations");
      if (k < 0 || k != std::floor(k) || k > 1e9) throw InputError("--max-iterations needs a non-negative integer");
      a.max_iterations = static_cast<int>(k);
    } else if (arg == "--hessian") {
      a.hessian = value();
      if (a.hessian != "exact" && a.hessian != "limited-memory")
        throw InputError("--hessian must be exact or limited-memory, got '" + a.hessian + "'");
    } else if (arg == "--linear-solver") {
      a.linear_solver = value();
    } else if (arg == "--threshold") {
      a.threshold = ParseNumber(value(), "--threshold");
      if (!(a.threshold > 0)) throw InputError("--threshold must be positive");
    } else if (arg == "--costate-threshold") {
      a.costate_threshold = ParseNumber(value(), "--costate-threshold");
      if (!(a.costate_threshold > 0)) throw InputError("--costate-threshold must be positive");
    } else if (ParseLoadOption(arg, value, &a.load)) {
    } else if (arg == "--quiet") {
      a.quiet = true;
    } else if (!arg.empty() && arg[0] == '-') {
      throw InputError("unknown option '" + arg + "' of verify --direct" + Suggestion(arg, known) + " (see costate --help)");
    } else {
      throw InputError("unexpected argument '" + arg + "': use costate verify --direct OUTDIR");
    }
  }
  if (a.outdir.empty()) throw InputError("verify --direct needs OUTDIR");
  return a;
}

}  // namespace

int VerifyDirect(const std::vector<std::string>& raw_args) {
  DirectArgs args;
  try {
    args = ParseArgs(raw_args);
  } catch (const InputError& e) {
    std::cerr << "costate verify: " << e.what() << "\n";
    return kExitBadInput;
  }
  DirectCheckOptions options;
  options.ipopt.tolerance = args.tol;
  options.ipopt.max_iterations = args.max_iterations;
  options.ipopt.hessian = args.hessian == "exact" ? DirectHessian::kExact : DirectHessian::kLimitedMemory;
  options.ipopt.linear_solver = args.linear_solver;
  options.from_solution = args.start == "solution";
  options.threshold = args.threshold;
  options.costate_threshold = args.costate_threshold;
  std::string why;
  if (!IpoptAvailable(&why)) {
    std::cerr << "costate verify --direct: " << why << " (the direct transcription needs Ipopt: coinor-libipopt-dev)\n";
    return kExitBadInput;
  }
  if (!options.ipopt.IsValid(&why)) {
    std::cerr << "costate verify --direct: " << why << "\n";
    return kExitBadInput;
  }
  const std::unique_ptr<SolvedOutput> solved = LoadOrReport(args.outdir, args.load);
  if (!solved) return kExitBadInput;
  const Problem& problem = solved->model.GetProblem();
  if (!args.quiet)
    std::cout << "direct verification of " << solved->solution_path << " (model " << problem.Name() << ", "
              << solved->solution.Intervals() << " intervals, Ipopt from the "
              << (options.from_solution ? "solve's states and controls" : "model's guess") << ")\n";
  DirectCheck check;
  try {
    check = CheckDirect(*solved, options);
  } catch (const std::exception& e) {
    std::cerr << "costate verify: " << e.what() << "\n";
    return kExitBadInput;
  }
  const DirectResult& direct = check.direct;
  const DirectComparison& comparison = check.comparison;
  if (!args.quiet) {
    for (const std::string& note : solved->notes) std::cout << "note: " << note << "\n";
    std::cout << direct.BriefReport() << "\n";
    if (check.compared) std::cout << comparison.Report(problem);
  }
  std::cout << check.verdict << "\n";

  JsonWriter j;
  j.BeginObject();
  j.Field("status", check.passed ? "passed" : "failed");
  j.Field("message", check.verdict);
  j.BeginObject("model").Field("name", problem.Name()).Field("file", solved->model.File()).Field("hash", problem.Hash())
      .Field("summary_hash", solved->summary_hash).EndObject();
  j.Field("solution", solved->solution_path);
  j.Field("intervals", solved->solution.Intervals());
  j.BeginObject("options").Field("start", args.start).Field("tol", args.tol).Field("max_iterations", args.max_iterations)
      .Field("hessian", args.hessian).Field("linear_solver", args.linear_solver).Field("threshold", args.threshold)
      .Field("costate_threshold", args.costate_threshold).EndObject();
  j.BeginObject("ipopt").Field("status", ToString(direct.status)).Field("ipopt_status", direct.ipopt_status)
      .Field("ipopt_status_name", direct.ipopt_status_name).Field("message", direct.message)
      .Field("iterations", direct.iterations).Field("constraint_violation", direct.constraint_violation)
      .Field("dual_infeasibility", direct.dual_infeasibility).Field("seconds", direct.seconds).EndObject();
  if (check.compared) {
    j.BeginObject("objective").Field("direct", comparison.direct_objective).Field("indirect", comparison.indirect_objective)
        .Field("gap", comparison.objective_gap).Field("relative_gap", comparison.relative_objective_gap).EndObject();
    j.BeginObject("costates");
    for (int i = 0; i < problem.NumStates(); ++i)
      j.BeginObject(problem.CostateNames()[i]).Field("max_error", comparison.costate_error[i])
          .Field("relative", comparison.scaled_costate_error[i]).EndObject();
    j.EndObject();
    j.Field("max_relative_costate_error", comparison.max_scaled_costate_error);
    j.Field("multiplier_midpoint_identity", comparison.max_scaled_midpoint_error);
    j.Field("max_state_error", comparison.max_state_error);
    j.Field("max_control_error", comparison.max_control_error);
  }
  j.BeginArray("notes");
  for (const std::string& note : solved->notes) j.Value(note);
  j.EndArray();
  j.EndObject();
  const fs::path outdir(args.outdir);
  const fs::path json_path = outdir / "verify_direct.json";
  std::ofstream out(json_path);
  out << j.str();
  if (!out) {
    std::cerr << "costate verify: cannot write " << json_path.string() << "\n";
    return kExitBadInput;
  }
  if (!direct.solution.nodes.empty()) {
    try {
      direct.solution.WriteCsv((outdir / "direct_solution.csv").string());
    } catch (const std::exception& e) {
      std::cerr << "costate verify: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  if (!args.quiet) std::cout << "written " << json_path.string() << " and " << (outdir / "direct_solution.csv").string() << "\n";
  if (!check.passed) std::cerr << "costate verify --direct: " << check.verdict << "\n";
  if (direct.status == SolveStatus::kInvalidInput) return kExitBadInput;
  return check.passed ? kExitConverged : kExitNotConverged;
}

}  // namespace costate::cli
