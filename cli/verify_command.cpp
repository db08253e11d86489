// `costate verify --shooting OUTDIR`: IDAS shooting verification of a solve's results (method.md
// section 7, adapters/idas). Loads the folder (run/output.hpp: model, constants, parameters,
// solution), integrates the necessary conditions from the nodes over windows of intervals, prints
// the defect per window, writes OUTDIR/verify_shooting.json.
// Exit codes: 0 the max scaled defect is below the threshold, 1 it is not (or a window failed),
// 2 bad input (missing files, unreadable summary, unknown names, a build without IDAS).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "arguments.hpp"
#include "commands.hpp"
#include "costate/did_you_mean.hpp"
#include "costate/errors.hpp"
#include "costate/run/json_writer.hpp"
#include "costate/run/output.hpp"
#include "costate/idas/shooting_verification.hpp"

namespace costate::cli {

namespace fs = std::filesystem;

namespace {

// ---- arguments ----

struct VerifyArgs {
  std::string shooting;  // OUTDIR
  int window = 4;
  double rtol = 1e-10;
  double atol = 1e-12;
  double threshold = 1e-4;
  long max_steps = 50000;
  bool frozen_controls = false;
  LoadOptions load;  // --model, --data, --interpolation, --cache
  bool quiet = false;
};

VerifyArgs ParseVerifyArgs(const std::vector<std::string>& args) {
  VerifyArgs a;
  bool have_mode = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw InputError("option " + arg + " needs a value");
      return args[++i];
    };
    if (arg == "--shooting") {
      a.shooting = value();
      have_mode = true;
    } else if (arg == "--window") {
      const double m = ParseNumber(value(), "--window");
      if (m < 1 || m != std::floor(m) || m > 1e9) throw InputError("--window needs a positive number of intervals");
      a.window = static_cast<int>(m);
    } else if (arg == "--rtol") {
      a.rtol = ParseNumber(value(), "--rtol");
      if (!(a.rtol > 0)) throw InputError("--rtol must be positive");
    } else if (arg == "--atol") {
      a.atol = ParseNumber(value(), "--atol");
      if (!(a.atol > 0)) throw InputError("--atol must be positive");
    } else if (arg == "--threshold") {
      a.threshold = ParseNumber(value(), "--threshold");
      if (!(a.threshold > 0)) throw InputError("--threshold must be positive");
    } else if (arg == "--max-steps") {
      const double k = ParseNumber(value(), "--max-steps");
      if (k < 1 || k != std::floor(k)) throw InputError("--max-steps needs a positive integer");
      a.max_steps = static_cast<long>(k);
    } else if (arg == "--frozen-controls") {
      a.frozen_controls = true;
    } else if (ParseLoadOption(arg, value, &a.load)) {
    } else if (arg == "--quiet") {
      a.quiet = true;
    } else if (!arg.empty() && arg[0] == '-') {
      throw InputError("unknown option '" + arg + "'" +
                       Suggestion(arg, {"--shooting", "--window", "--rtol", "--atol", "--threshold", "--max-steps",
                                        "--frozen-controls", "--model", "--data", "--interpolation", "--cache", "--quiet"}) +
                       " (see costate --help)");
    } else {
      throw InputError("unexpected argument '" + arg + "': use costate verify --shooting OUTDIR");
    }
  }
  if (!have_mode) throw InputError("verify needs a mode: costate verify --shooting OUTDIR");
  return a;
}

}  // namespace

int Verify(const std::vector<std::string>& raw_args) {
  // --direct OUTDIR: the Ipopt direct transcription on the solve's mesh (direct_command.cpp).
  if (std::find(raw_args.begin(), raw_args.end(), "--direct") != raw_args.end()) return VerifyDirect(raw_args);
  VerifyArgs args;
  try {
    args = ParseVerifyArgs(raw_args);
  } catch (const InputError& e) {
    std::cerr << "costate verify: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (std::string why; !ShootingAvailable(&why)) {
    std::cerr << "costate verify --shooting: this costate was built without the IDAS shooting verification (" << why << ")\n";
    return kExitBadInput;
  }
  const fs::path outdir(args.shooting);
  const std::unique_ptr<SolvedOutput> solved = LoadOrReport(args.shooting, args.load);
  if (!solved) return kExitBadInput;
  std::unique_ptr<ShootingVerification> check;
  try {
    ShootingOptions options;
    options.window = args.window;
    options.rtol = args.rtol;
    options.atol = args.atol;
    options.threshold = args.threshold;
    options.max_steps = args.max_steps;
    options.frozen_controls = args.frozen_controls;
    check = std::make_unique<ShootingVerification>(solved->model.GetProblem(), solved->constants, solved->tables, options);
  } catch (const std::exception& e) {
    std::cerr << "costate verify: " << e.what() << "\n";
    return kExitBadInput;
  }
  const Solution& solution = solved->solution;
  const std::vector<std::string>& notes = solved->notes;
  const symbolic::BuildResult& build = solved->model.Build();
  const std::string& model_file = solved->model.File();
  const std::string& summary_hash = solved->summary_hash;
  const std::string solution_path = solved->solution_path;

  ShootingReport report;
  try {
    report = check->Run(solution);
  } catch (const InputError& e) {
    std::cerr << "costate verify: " << e.what() << "\n";
    return kExitBadInput;
  }

  if (!args.quiet) {
    std::cout << "shooting verification of " << solution_path << " (model " << build.model_name << ", "
              << solution.Intervals() << " intervals, window " << args.window << ", rtol " << args.rtol << ", atol "
              << args.atol << (args.frozen_controls ? ", the solution's controls frozen on each interval" : "") << ")\n";
    for (const std::string& note : notes) std::cout << "note: " << note << "\n";
    std::cout << report.Table();
  } else {
    std::cout << report.message << "\n";
  }

  JsonWriter j;
  j.BeginObject();
  j.Field("status", report.Passed() ? "passed" : "failed");
  j.Field("message", report.message);
  j.BeginObject("model").Field("name", build.model_name).Field("file", model_file).Field("hash", build.hash)
      .Field("summary_hash", summary_hash).EndObject();
  j.Field("solution", solution_path);
  j.Field("intervals", solution.Intervals());
  j.BeginObject("options").Field("window", args.window).Field("rtol", args.rtol).Field("atol", args.atol)
      .Field("threshold", args.threshold).Field("max_steps", static_cast<double>(args.max_steps))
      .Field("frozen_controls", args.frozen_controls).EndObject();
  j.Field("integrated_all_windows", report.ok);
  j.Field("max_defect", report.max_defect);
  j.Field("rms_defect", report.rms_defect);
  j.Field("worst_window", report.worst_window);
  j.Field("failed_windows", report.failed_windows);
  j.Field("boundary_residual", report.boundary_residual);
  j.Field("boundary_worst", report.boundary_worst);
  j.BeginArray("notes");
  for (const std::string& note : notes) j.Value(note);
  j.EndArray();
  j.BeginArray("windows");
  for (const ShootingWindow& w : report.windows) {
    j.BeginObject().Field("index", w.index).Field("first_node", w.first_node).Field("last_node", w.last_node)
        .Field("z_begin", w.z_begin).Field("z_end", w.z_end).Field("ok", w.ok).Field("flag", w.flag);
    if (w.ok)
      j.Field("max_defect", w.max_defect).Field("rms_defect", w.rms_defect).Field("end_defect", w.end_defect)
          .Field("worst_node", w.worst_node).Field("worst", w.worst_name);
    else
      j.Field("message", w.message).Field("failed_at", w.failed_at);
    j.Field("steps", static_cast<double>(w.steps)).Field("residual_evaluations", static_cast<double>(w.residual_evaluations))
        .Field("jacobian_evaluations", static_cast<double>(w.jacobian_evaluations)).EndObject();
  }
  j.EndArray();
  j.EndObject();
  const fs::path json_path = outdir / "verify_shooting.json";
  std::ofstream out(json_path);
  out << j.str();
  if (!out) {
    std::cerr << "costate verify: cannot write " << json_path.string() << "\n";
    return kExitBadInput;
  }
  if (!args.quiet) std::cout << "written " << json_path.string() << "\n";
  if (!report.Passed()) std::cerr << "costate verify: " << report.message << "\n";
  return report.Passed() ? kExitConverged : kExitNotConverged;
}

}  // namespace costate::cli
