// `costate solve`: the arguments of a run (run/run.hpp) and its files (run/output.hpp). Also
// `costate solvers`.
#include <signal.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "arguments.hpp"
#include "commands.hpp"
#include "costate/registry/registry.hpp"
#include "costate/errors.hpp"
#include "costate/run/output.hpp"
#include "costate/run/run.hpp"
#include "costate/run/tee_stream.hpp"

namespace costate::cli {

namespace fs = std::filesystem;

namespace {

// Set by SIGINT or SIGTERM during a solve: the run's evaluations then fail, every backend stops at
// its next evaluation, and the last iterate is written with status "interrupted". The handler is
// reset by its first signal, so a second one ends the process at once.
std::atomic<bool> g_interrupted{false};
extern "C" void OnInterrupt(int) { g_interrupted = true; }

void CatchInterrupts() {
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

struct SolveArgs {
  std::string model;
  int mesh = 0;
  std::vector<std::pair<std::string, double>> set;
  std::vector<DataSource> data;
  std::string interpolation = "linear";
  std::string guess;
  // Where the first solve starts: the model's guess, the direct transcription, or the model's
  // guess with the direct transcription as the fallback when that solve fails (auto).
  std::string start = "auto";
  bool start_given = false;
  double tol = 1e-10;
  bool tol_given = false;
  int max_iterations = 200;
  bool max_iterations_given = false;
  double time_limit = 0.0;  // seconds of the solve (after generation and compilation); 0: none
  std::string solver = kDefaultBackend;
  std::vector<std::pair<std::string, std::string>> solver_options;  // --solver-option NAME=VALUE, in order
  std::vector<ContinuationParameter> continuation;
  bool no_continuation = false;
  std::vector<std::pair<std::string, std::string>> continuation_options;  // --continuation-option NAME=VALUE
  bool restricted = false;
  std::vector<std::string> verify;  // "shooting", "direct": run `costate verify` after the solve
  std::string output;
  bool force = false;
  bool quiet = false;
  bool progress = false;  // the terminal shows a line per continuation step and start
  bool trace = false;
  std::string cache;
};

[[noreturn]] void BadArgument(const std::string& message) { throw InputError(message); }

// --continuation-option NAME=VALUE: the step control of RunContinuation (continuation.hpp).
void SetContinuationOption(ContinuationOptions* options, const std::string& name, const std::string& text) {
  std::string why;
  if (!options->Set(name, ParseNumber(text, "--continuation-option " + name), &why))
    BadArgument("--continuation-option " + name + "=" + text + ": " + why);
}

SolveArgs ParseSolveArgs(const std::vector<std::string>& args) {
  SolveArgs a;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) BadArgument("option " + arg + " needs a value");
      return args[++i];
    };
    if (arg == "--mesh") {
      const std::string text = value();
      double n = ParseNumber(text, "--mesh");
      if (n < 1 || n != std::floor(n)) BadArgument("--mesh needs a positive number of intervals");
      if (n > 2147483647.0) BadArgument("--mesh " + text + " exceeds the 32-bit index range");
      a.mesh = static_cast<int>(n);
    } else if (arg == "--set") {
      auto [name, v] = SplitAssignment(value(), "--set");
      a.set.push_back({name, ParseNumber(v, "--set " + name)});
    } else if (arg == "--data") {
      a.data.push_back(ParseDataSource(value()));
    } else if (arg == "--interpolation") {
      a.interpolation = value();
    } else if (arg == "--guess") {
      a.guess = value();
    } else if (arg == "--start") {
      a.start = value();
      a.start_given = true;
      if (a.start != "guess" && a.start != "direct" && a.start != "auto")
        BadArgument("--start expects guess, direct or auto, got '" + a.start + "'");
    } else if (arg == "--tol") {
      a.tol = ParseNumber(value(), "--tol");
      if (!(a.tol > 0)) BadArgument("--tol must be positive");
      a.tol_given = true;
    } else if (arg == "--time-limit") {
      a.time_limit = ParseNumber(value(), "--time-limit");
      if (!(a.time_limit > 0.0) || a.time_limit > 1e9) BadArgument("--time-limit needs a positive number of seconds");
    } else if (arg == "--max-iterations") {
      double k = ParseNumber(value(), "--max-iterations");
      if (k < 1 || k != std::floor(k)) BadArgument("--max-iterations needs a positive integer");
      a.max_iterations = static_cast<int>(k);
      a.max_iterations_given = true;
    } else if (arg == "--solver") {
      a.solver = value();
    } else if (arg == "--solver-option") {
      a.solver_options.push_back(SplitAssignment(value(), "--solver-option"));
    } else if (arg == "--continuation") {
      auto [name, range] = SplitAssignment(value(), "--continuation");
      auto colon = range.find(':');
      if (colon == std::string::npos) BadArgument("--continuation expects NAME=START:END, got '" + name + "=" + range + "'");
      ContinuationParameter p;
      p.name = name;
      p.start = ParseNumber(range.substr(0, colon), "--continuation start");
      p.end = ParseNumber(range.substr(colon + 1), "--continuation end");
      if (p.start > 0 && p.end > 0 && std::max(p.start, p.end) >= 10 * std::min(p.start, p.end)) p.blend = Blend::kGeometric;
      a.continuation.push_back(p);
    } else if (arg == "--continuation-option") {
      a.continuation_options.push_back(SplitAssignment(value(), "--continuation-option"));
    } else if (arg == "--no-continuation") {
      a.no_continuation = true;
    } else if (arg == "--restricted") {
      a.restricted = true;
    } else if (arg == "--verify") {
      const std::string kind = value();
      if (kind != "shooting" && kind != "direct") BadArgument("--verify expects shooting or direct, got '" + kind + "'");
      a.verify.push_back(kind);
    } else if (arg == "-o" || arg == "--output") {
      a.output = value();
    } else if (arg == "--force") {
      a.force = true;
    } else if (arg == "--quiet") {
      a.quiet = true;
    } else if (arg == "--progress") {
      a.progress = true;
    } else if (arg == "--trace") {
      a.trace = true;
    } else if (arg == "--cache") {
      a.cache = value();
    } else if (!arg.empty() && arg[0] == '-') {
      BadArgument("unknown option '" + arg + "' (see costate --help)");
    } else if (a.model.empty()) {
      a.model = arg;
    } else {
      BadArgument("unexpected argument '" + arg + "': solve takes one model file");
    }
  }
  if (a.model.empty()) BadArgument("solve needs a model file: costate solve MODEL.yaml");
  // --guess direct is --start direct; --guess FILE is its own start.
  if (a.guess == "direct") {
    if (a.start_given && a.start != "direct") BadArgument("--guess direct contradicts --start " + a.start);
    a.start = "direct";
    a.guess.clear();
  } else if (!a.guess.empty()) {
    if (a.start_given) BadArgument("--start and --guess FILE exclude each other: a guess file is the start");
    a.start = "guess";
  }
  return a;
}

// The options of --solver: --max-iterations, --tol, --restricted (newton), then every
// --solver-option in order. InputError for --tol or --restricted with another solver.
std::vector<std::pair<std::string, std::string>> SolverOptions(const SolveArgs& args) {
  const bool newton = args.solver == "newton";
  if ((args.tol_given || args.restricted) && !newton)
    BadArgument(std::string(args.tol_given ? "--tol" : "--restricted") + " sets an option of the newton solver; for '" + args.solver +
                "' use --solver-option (costate solvers " + args.solver + " lists its options)");
  std::vector<std::pair<std::string, std::string>> options;
  if (args.max_iterations_given || newton) options.push_back({"max_iterations", std::to_string(args.max_iterations)});
  if (newton) options.push_back({"tolerance", FormatExactDouble(args.tol)});
  if (newton && args.restricted) options.push_back({"restricted", "true"});
  options.insert(options.end(), args.solver_options.begin(), args.solver_options.end());
  return options;
}

RunOptions ToRunOptions(const SolveArgs& args) {
  RunOptions options;
  options.intervals = args.mesh;
  options.constants = args.set;
  options.data = args.data;
  options.interpolation = args.interpolation;
  options.start = args.start == "direct" ? Start::kDirect : args.start == "guess" ? Start::kGuess : Start::kAuto;
  options.solver = args.solver;
  options.solver_options = SolverOptions(args);
  if (!args.continuation.empty())
    options.continuation = std::vector<ContinuationPhase>{{"command line", args.continuation}};
  else if (args.no_continuation)
    options.continuation = std::vector<ContinuationPhase>();
  for (const auto& [name, value] : args.continuation_options)
    SetContinuationOption(&options.continuation_options, name, value);
  options.time_limit = args.time_limit;
  options.interrupt = &g_interrupted;
  options.log_level = args.trace ? 2 : 1;
  return options;
}

}  // namespace

int Solve(const std::vector<std::string>& raw_args) {
  SolveArgs args;
  RunOptions options;
  try {
    args = ParseSolveArgs(raw_args);
    options = ToRunOptions(args);
    MakeConfiguredBackend(options.solver, options.solver_options);  // a bad solver or option before any build
  } catch (const InputError& e) {
    std::cerr << "costate solve: " << e.what() << "\n";
    return kExitBadInput;
  }
  // The terminal gets the whole log, or (--progress) a line per continuation step, or nothing
  // (--quiet); iterations.log gets the whole log.
  std::ofstream log_file;
  TeeStream log(args.quiet || args.progress ? nullptr : &std::cout, &log_file);
  options.log = &log;
  options.progress = args.progress ? &std::cout : nullptr;
  std::string outdir;
  std::unique_ptr<Run> run;
  try {
    symbolic::BuildOptions build_options;
    build_options.cache_dir = args.cache;
    const Model model = Model::FromFile(args.model, build_options);
    const symbolic::BuildResult& build = model.Build();
    if (!build.cache_note.empty()) std::cerr << "costate solve: " << build.cache_note << "\n";
    if (!args.quiet)
      std::cout << "model " << build.model_name << " (hash " << build.hash << "): "
                << (build.from_cache ? "plugin from cache" : "generated and compiled") << "\n";
    outdir = args.output.empty() ? (fs::path("out") / model.Settings().name).string() : args.output;
    CheckOutputFolder(outdir, args.force, args.guess);
    if (!args.guess.empty()) {
      std::vector<std::string> notes;
      options.guess = ReadGuess(args.guess, model.GetProblem(), &notes);
      if (!args.quiet)
        for (const auto& note : notes) std::cout << "guess: " << note << "\n";
    }
    run = std::make_unique<Run>(model, options);
    PrepareOutputFolder(outdir);
  } catch (const symbolic::ModelError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "costate solve: " << e.what() << "\n";
    return kExitBadInput;
  }
  log_file.open(fs::path(outdir) / "iterations.log");
  g_interrupted = false;
  CatchInterrupts();
  const RunResult result = run->Solve();
  const Summary& summary = result.summary;
  try {
    WriteResults(result, outdir);
  } catch (const std::exception& e) {
    std::cerr << "costate solve: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!args.quiet) {
    if (summary.objective_ok) std::cout << "objective " << summary.objective.total << " (penalty part " << summary.objective.penalty << ")\n";
    std::cout << "results in " << outdir << "/ (solution.csv, summary.json, iterations.log)\n";
  }
  if (!summary.controls_error.empty())
    std::cerr << "costate solve: the controls of the last iterate are NaN in solution.csv: " << summary.controls_error << "\n";
  if (!summary.Converged()) {
    std::cerr << "costate solve: " << ToString(summary.status) << ": " << summary.message << "\n";
    return kExitNotConverged;
  }
  // --verify: the same checks as `costate verify --shooting|--direct OUTDIR` on the files just written.
  int verdict = kExitConverged;
  for (const std::string& kind : args.verify)
    if (Verify({"--" + kind, outdir, "--model", args.model}) != kExitConverged) verdict = kExitNotConverged;
  return verdict;
}

// `costate solvers`: every backend with its availability; `costate solvers NAME`: its options.
int Solvers(const std::vector<std::string>& args) {
  if (args.size() > 1) {
    std::cerr << "costate solvers: expected at most one solver name\n";
    return kExitBadInput;
  }
  if (args.empty()) {
    for (const BackendInfo& b : ListBackends()) {
      std::string line = b.name;
      line.resize(std::max<size_t>(line.size() + 1, 8), ' ');
      line += b.available ? "available    " : "unavailable  ";
      line += b.description;
      if (!b.available) line += " (" + b.reason + ")";
      if (b.name == kDefaultBackend) line += " [default]";
      std::cout << line << "\n";
    }
    std::cout << "options of one solver: costate solvers NAME; set them with costate solve --solver NAME --solver-option OPTION=VALUE\n";
    return kExitConverged;
  }
  std::string why;
  std::unique_ptr<SolverBackend> backend = MakeBackend(args[0], &why);
  if (!backend) {
    std::cerr << "costate solvers: " << why << "\n";
    return kExitBadInput;
  }
  std::string reason;
  const bool available = backend->Available(&reason);
  std::cout << backend->Name() << ": " << backend->Description() << (available ? "" : " (unavailable: " + reason + ")") << "\n";
  for (const OptionEntry& e : backend->Options().Entries()) {
    std::string line = "  " + e.name + " = " + e.get();
    line.resize(std::max<size_t>(line.size() + 2, 44), ' ');
    std::cout << line << e.help << " (" << e.type << ")\n";
  }
  return kExitConverged;
}

}  // namespace costate::cli
