// `costate verify --shooting OUTDIR`: IDAS shooting verification of a solve's results (method.md
// section 7, adapters/idas). Reads OUTDIR/summary.json (model file, constants, parameters) and
// OUTDIR/solution.csv, rebuilds the plugin (cached), integrates the necessary conditions from the
// nodes over windows of intervals, prints the defect per window, writes OUTDIR/verify_shooting.json.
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
#include "data_arguments.hpp"
#include "json_reader.hpp"
#include "direct_command.hpp"
#include "costate/data_table.hpp"
#include "costate/did_you_mean.hpp"
#include "costate/errors.hpp"
#include "costate/problem.hpp"
#include "costate/solution.hpp"
#include "costate/symbolic/generator.hpp"
#include "json_writer.hpp"
#ifdef COSTATE_WITH_IDAS
#include "costate/idas/shooting_verification.hpp"
#endif

namespace costate::cli {

namespace fs = std::filesystem;

namespace {

// ---- arguments ----

struct VerifyArgs {
  std::string shooting;  // OUTDIR
  std::string model;     // overrides summary.json's model file
  int window = 4;
  double rtol = 1e-10;
  double atol = 1e-12;
  double threshold = 1e-4;
  long max_steps = 50000;
  bool frozen_controls = false;
  std::vector<DataArgument> data;
  std::string interpolation = "linear";
  std::string cache;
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
#ifndef COSTATE_WITH_IDAS
  std::cerr << "costate verify --shooting: this costate was built without the IDAS shooting verification "
               "(SUNDIALS 6.4 with KLU not found, or COSTATE_WITH_IDAS=OFF)\n";
  return kExitBadInput;
#else
  const fs::path outdir(args.shooting);
  const fs::path summary_path = outdir / "summary.json", solution_path = outdir / "solution.csv";
  std::unique_ptr<ShootingVerification> check;
  Solution solution;
  std::string model_file, summary_hash;
  symbolic::BuildResult build;
  std::vector<std::string> notes;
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
    Problem problem = Problem::Load(build.plugin_path, build.hash);
    if (!summary_hash.empty() && summary_hash != build.hash)
      notes.push_back("the model hash " + build.hash + " differs from the solve's " + summary_hash +
                      " (model file or generator changed since the solve)");
    if (const Json* status = summary.Find("status"); status && status->type == Json::Type::kString && status->string != "converged")
      notes.push_back("the solve did not converge (status '" + status->string + "'): the defect measures its last iterate");

    // Constants by name: the solve's values; a name the model does not know is an error.
    std::vector<double> constants = problem.DefaultConstants();
    if (const Json* c = summary.Find("constants"); c && c->type == Json::Type::kObject) {
      std::vector<char> seen(constants.size(), 0);
      for (const auto& [name, value] : c->object) {
        const int k = problem.FindConstant(name);
        if (k < 0)
          throw InputError(summary_path.string() + ": unknown constant '" + name + "' of model '" + problem.Name() + "'" +
                           Suggestion(name, problem.ConstantNames()));
        if (value.type != Json::Type::kNumber)
          throw InputError(summary_path.string() + ": constant '" + name + "' is not a number");
        constants[k] = value.number;
        seen[k] = 1;
      }
      for (size_t k = 0; k < seen.size(); ++k)
        if (!seen[k]) notes.push_back("constant '" + problem.Constants()[k].name + "' not in the summary: its default");
    } else {
      notes.push_back("no constants in the summary: the model's defaults");
    }

    ShootingVerification::DataTables data = LoadDataTables(problem.DataNames(), settings.data, model_file, args.data, args.interpolation);

    solution = Solution::ReadCsv(solution_path.string(), problem, &notes);
    if (auto rho = ParametersFromSummary(summary, problem.ParamNames()); !rho.empty()) solution.rho = rho;

    ShootingOptions options;
    options.window = args.window;
    options.rtol = args.rtol;
    options.atol = args.atol;
    options.threshold = args.threshold;
    options.max_steps = args.max_steps;
    options.frozen_controls = args.frozen_controls;
    check = std::make_unique<ShootingVerification>(problem, constants, std::move(data), options);
  } catch (const symbolic::ModelError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "costate verify: " << e.what() << "\n";
    return kExitBadInput;
  }

  ShootingReport report;
  try {
    report = check->Run(solution);
  } catch (const InputError& e) {
    std::cerr << "costate verify: " << e.what() << "\n";
    return kExitBadInput;
  }

  if (!args.quiet) {
    std::cout << "shooting verification of " << solution_path.string() << " (model " << build.model_name << ", "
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
  j.Field("solution", solution_path.string());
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
#endif
}

}  // namespace costate::cli
