// `costate verify --direct OUTDIR` and `--guess direct` (method.md section 7, adapters/ipopt).
//
// verify --direct reads OUTDIR/summary.json (model file, hash, constants, parameters) and
// OUTDIR/solution.csv, solves the direct transcription on the same mesh with Ipopt (from the
// solve's states and controls, or from the model's guess with --start guess), and compares: the
// objective gap and the costates against the multipliers (for a constant mass matrix A the two
// methods are the same discrete scheme, so both agree to the solvers' tolerances; with a
// state-dependent A the costates differ by O(h^2), the objectives by O(h^4)). Writes
// OUTDIR/verify_direct.json and OUTDIR/direct_solution.csv. Exit codes: 0 passed, 1 a difference
// above its threshold or Ipopt did not converge, 2 bad input (missing files, unknown names, an
// unavailable linear solver, a build without Ipopt).
#include "direct_command.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "arguments.hpp"
#include "commands.hpp"
#include "data_arguments.hpp"
#include "json_reader.hpp"
#include "costate/data_table.hpp"
#include "costate/did_you_mean.hpp"
#include "costate/errors.hpp"
#include "costate/ipopt/direct_transcription.hpp"
#include "costate/problem.hpp"
#include "costate/symbolic/generator.hpp"
#include "json_writer.hpp"

namespace costate::cli {

namespace fs = std::filesystem;

namespace {

struct DirectArgs {
  std::string outdir;
  std::string model;
  std::string start = "solution";  // or "guess"
  double tol = 1e-10;
  int max_iterations = 3000;
  std::string hessian = "exact";
  std::string linear_solver = "mumps";
  double threshold = 1e-6;           // relative objective gap
  double costate_threshold = 1e-3;   // largest costate difference relative to the costate's size
  std::vector<DataArgument> data;
  std::string interpolation = "linear";
  std::string cache;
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
    } else if (arg == "--model") {
      a.model = value();
    } else if (arg == "--data") {
      a.data.push_back(ParseDataArgument(value()));
    } else if (arg == "--interpolation") {
      a.interpolation = value();
    } else if (arg == "--cache") {
      a.cache = value();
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
  std::string why;
  if (!IpoptAvailable(&why)) {
    std::cerr << "costate verify --direct: " << why << " (the direct transcription needs Ipopt: coinor-libipopt-dev)\n";
    return kExitBadInput;
  }
  DirectOptions options;
  options.tolerance = args.tol;
  options.max_iterations = args.max_iterations;
  options.hessian = args.hessian == "exact" ? DirectHessian::kExact : DirectHessian::kLimitedMemory;
  options.linear_solver = args.linear_solver;
  if (args.start == "solution") {
    // From the solve's optimum: a small initial barrier parameter and a short push from the bounds,
    // so that Ipopt polishes that point rather than re-solving from the barrier's centre (which, on
    // a non-convex lap, can end at a neighbouring local optimum and prove nothing).
    options.ipopt_numeric_options.push_back({"mu_init", 1e-8});
    options.ipopt_numeric_options.push_back({"bound_push", 1e-10});
    options.ipopt_numeric_options.push_back({"bound_frac", 1e-10});
    options.ipopt_string_options.push_back({"warm_start_init_point", "yes"});
  }
  if (!options.IsValid(&why)) {
    std::cerr << "costate verify --direct: " << why << "\n";
    return kExitBadInput;
  }

  const fs::path outdir(args.outdir);
  const fs::path summary_path = outdir / "summary.json", solution_path = outdir / "solution.csv";
  std::vector<std::string> notes;
  std::string model_file, summary_hash;
  symbolic::BuildResult build;
  std::unique_ptr<Problem> problem;
  std::unique_ptr<Discretisation> disc;
  std::unique_ptr<DirectTranscription> nlp;
  Solution solution;
  std::vector<double> z, w_start;
  try {
    for (const fs::path& p : {summary_path, solution_path})
      if (!fs::exists(p)) throw InputError(p.string() + " does not exist (run costate solve -o " + outdir.string() + " first)");
    const Json summary = ReadJsonFile(summary_path);
    if (summary.type != Json::Type::kObject) throw InputError(summary_path.string() + ": not a JSON object");
    model_file = ModelFileFromSummary(summary, summary_path, args.model, &summary_hash);
    const symbolic::ModelSettings settings = symbolic::ReadSettings(model_file);
    symbolic::BuildOptions build_options;
    build_options.cache_dir = args.cache;
    build = symbolic::BuildPlugin(model_file, build_options);
    if (!build.cache_note.empty()) notes.push_back(build.cache_note);
    problem = std::make_unique<Problem>(Problem::Load(build.plugin_path, build.hash));
    if (!summary_hash.empty() && summary_hash != build.hash)
      notes.push_back("the model hash " + build.hash + " differs from the solve's " + summary_hash);
    if (const Json* status = summary.Find("status"); status && status->type == Json::Type::kString && status->string != "converged")
      notes.push_back("the solve did not converge (status '" + status->string + "'): its last iterate is compared");

    std::vector<double> constants = problem->DefaultConstants();
    if (const Json* c = summary.Find("constants"); c && c->type == Json::Type::kObject) {
      for (const auto& [name, value] : c->object) {
        const int k = problem->FindConstant(name);
        if (k < 0)
          throw InputError(summary_path.string() + ": unknown constant '" + name + "' of model '" + problem->Name() + "'" +
                           Suggestion(name, problem->ConstantNames()));
        if (value.type != Json::Type::kNumber) throw InputError(summary_path.string() + ": constant '" + name + "' is not a number");
        constants[k] = value.number;
      }
    } else {
      notes.push_back("no constants in the summary: the model's defaults");
    }

    Discretisation::DataTables data = LoadDataTables(problem->DataNames(), settings.data, model_file, args.data, args.interpolation);

    solution = Solution::ReadCsv(solution_path.string(), *problem, &notes);
    if (auto rho = ParametersFromSummary(summary, problem->ParamNames()); !rho.empty()) solution.rho = rho;
    const Mesh mesh(solution.nodes);
    disc = std::make_unique<Discretisation>(*problem, mesh, data);
    disc->SetConstants(constants);
    z = disc->UnknownsFrom(solution, &notes);
    nlp = std::make_unique<DirectTranscription>(*problem, mesh, data, constants, options.control_bounds, options.bound_margin);
    if (args.start == "solution") w_start = nlp->StartFromSolution(solution);
  } catch (const symbolic::ModelError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "costate verify: " << e.what() << "\n";
    return kExitBadInput;
  }

  if (!args.quiet)
    std::cout << "direct verification of " << solution_path.string() << " (model " << build.model_name << ", "
              << solution.Intervals() << " intervals, Ipopt from the " << (args.start == "solution" ? "solve's states and controls" : "model's guess")
              << ")\n";
  const DirectResult direct = SolveDirect(*nlp, options, w_start);
  DirectComparison comparison;
  bool compared = false;
  std::string compare_error;
  if (!direct.z.empty()) {
    try {
      comparison = CompareWithIndirect(direct, *disc, z.data());
      compared = true;
    } catch (const std::exception& e) {
      compare_error = e.what();
    }
  }
  const bool converged = direct.Converged();
  const bool objective_ok = compared && comparison.relative_objective_gap <= args.threshold;
  const bool costates_ok = compared && comparison.max_scaled_costate_error <= args.costate_threshold;
  const bool passed = converged && objective_ok && costates_ok;
  std::string verdict;
  {
    char line[256];
    if (!converged)
      verdict = "Ipopt did not converge: " + direct.message;
    else if (!compared)
      verdict = "cannot compare: " + compare_error;
    else {
      std::snprintf(line, sizeof line, "%s: relative objective gap %.3e %s %.3g, costates %.3e %s %.3g", passed ? "passed" : "failed",
                    comparison.relative_objective_gap, objective_ok ? "<=" : ">", args.threshold,
                    comparison.max_scaled_costate_error, costates_ok ? "<=" : ">", args.costate_threshold);
      verdict = line;
    }
  }
  if (!args.quiet) {
    for (const std::string& note : notes) std::cout << "note: " << note << "\n";
    std::cout << direct.BriefReport() << "\n";
    if (compared) std::cout << comparison.Report(*problem);
    std::cout << verdict << "\n";
  } else {
    std::cout << verdict << "\n";
  }

  JsonWriter j;
  j.BeginObject();
  j.Field("status", passed ? "passed" : "failed");
  j.Field("message", verdict);
  j.BeginObject("model").Field("name", build.model_name).Field("file", model_file).Field("hash", build.hash)
      .Field("summary_hash", summary_hash).EndObject();
  j.Field("solution", solution_path.string());
  j.Field("intervals", solution.Intervals());
  j.BeginObject("options").Field("start", args.start).Field("tol", args.tol).Field("max_iterations", args.max_iterations)
      .Field("hessian", args.hessian).Field("linear_solver", args.linear_solver).Field("threshold", args.threshold)
      .Field("costate_threshold", args.costate_threshold).EndObject();
  j.BeginObject("ipopt").Field("status", ToString(direct.status)).Field("ipopt_status", direct.ipopt_status)
      .Field("ipopt_status_name", direct.ipopt_status_name).Field("message", direct.message)
      .Field("iterations", direct.iterations).Field("constraint_violation", direct.constraint_violation)
      .Field("dual_infeasibility", direct.dual_infeasibility).Field("seconds", direct.seconds).EndObject();
  if (compared) {
    j.BeginObject("objective").Field("direct", comparison.direct_objective).Field("indirect", comparison.indirect_objective)
        .Field("gap", comparison.objective_gap).Field("relative_gap", comparison.relative_objective_gap).EndObject();
    j.BeginObject("costates");
    for (int i = 0; i < problem->NumStates(); ++i)
      j.BeginObject(problem->CostateNames()[i]).Field("max_error", comparison.costate_error[i])
          .Field("relative", comparison.scaled_costate_error[i]).EndObject();
    j.EndObject();
    j.Field("max_relative_costate_error", comparison.max_scaled_costate_error);
    j.Field("multiplier_midpoint_identity", comparison.max_scaled_midpoint_error);
    j.Field("max_state_error", comparison.max_state_error);
    j.Field("max_control_error", comparison.max_control_error);
  }
  j.BeginArray("notes");
  for (const std::string& note : notes) j.Value(note);
  j.EndArray();
  j.EndObject();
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
  if (!passed) std::cerr << "costate verify --direct: " << verdict << "\n";
  if (direct.status == SolveStatus::kInvalidInput) return kExitBadInput;
  return passed ? kExitConverged : kExitNotConverged;
}

std::vector<double> DirectGuessUnknowns(Discretisation& disc, const Discretisation::DataTables& data,
                                        std::vector<std::string>* notes, bool* solved) {
  const int N = disc.NumIntervals();
  const int factor = N >= 40 ? 4 : N >= 20 ? 2 : 1;
  DirectOptions options;
  options.tolerance = 1e-8;
  DirectResult result;
  const Mesh coarse = CoarsenMesh(disc.GetMesh(), factor);
  Solution guess = DirectGuess(disc.GetProblem(), coarse, options, data, disc.Constants(), &result);
  if (solved) *solved = result.Converged();
  if (result.Converged()) {
    if (notes) notes->push_back("direct guess on " + std::to_string(coarse.Intervals()) + " intervals: " + result.BriefReport());
    return disc.UnknownsFrom(guess, notes);
  }
  if (notes) notes->push_back("direct guess failed (" + result.BriefReport() + "): starting from the model's guess");
  return disc.InitialGuess();
}

}  // namespace costate::cli
