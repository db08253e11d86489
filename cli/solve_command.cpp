// `costate solve`: model file -> cached plugin -> discretisation -> (continuation +) a backend chosen
// by name (newton, kinsol, ceres: adapters/registry) -> files. Also `costate solvers`.
#include <signal.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "arguments.hpp"
#include "commands.hpp"
#include "data_arguments.hpp"
#include "direct_command.hpp"
#include "costate/adapters/ipopt_backend.hpp"
#include "costate/adapters/registry.hpp"
#include "costate/discretisation.hpp"
#include "costate/errors.hpp"
#include "costate/output_file.hpp"
#include "costate/newton/continuation.hpp"
#include "costate/newton/newton_solver.hpp"
#include "costate/symbolic/generator.hpp"
#include "json_reader.hpp"
#include "json_writer.hpp"

namespace costate::cli {

namespace fs = std::filesystem;

namespace {

// Set by SIGINT or SIGTERM during a solve: the discretisation's evaluations then fail, every backend
// stops at its next evaluation, and the last iterate is written with status "interrupted". The
// handler is reset by its first signal, so a second one ends the process at once.
// --time-limit arms SIGALRM (setitimer), which stops the solve the same way.
std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_timed_out{false};
extern "C" void OnInterrupt(int) { g_interrupted = true; }
extern "C" void OnAlarm(int) {
  g_timed_out = true;
  g_interrupted = true;
}

void CatchInterrupts(double time_limit) {
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  if (time_limit > 0.0) {
    struct sigaction alarm_action {};
    alarm_action.sa_handler = OnAlarm;
    sigemptyset(&alarm_action.sa_mask);
    sigaction(SIGALRM, &alarm_action, nullptr);
    itimerval timer{};
    timer.it_value.tv_sec = static_cast<time_t>(time_limit);
    timer.it_value.tv_usec = static_cast<suseconds_t>((time_limit - std::floor(time_limit)) * 1e6);
    if (timer.it_value.tv_sec == 0 && timer.it_value.tv_usec == 0) timer.it_value.tv_usec = 1;
    setitimer(ITIMER_REAL, &timer, nullptr);
  }
}

void DisarmTimeLimit() {
  itimerval off{};
  setitimer(ITIMER_REAL, &off, nullptr);
}

// Writes to two streams (the terminal and the iteration log).
class TeeBuffer : public std::streambuf {
 public:
  TeeBuffer(std::streambuf* a, std::streambuf* b) : a_(a), b_(b) {}

 protected:
  int overflow(int ch) override {
    if (ch == EOF) return !EOF;
    if (a_) a_->sputc(static_cast<char>(ch));
    if (b_) b_->sputc(static_cast<char>(ch));
    return ch;
  }
  int sync() override {
    if (a_) a_->pubsync();
    if (b_) b_->pubsync();
    return 0;
  }

 private:
  std::streambuf* a_;
  std::streambuf* b_;
};

struct SolveArgs {
  std::string model;
  int mesh = 0;
  std::vector<std::pair<std::string, double>> set;
  std::vector<DataArgument> data;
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
  bool trace = false;
  std::string cache;
};

[[noreturn]] void BadArgument(const std::string& message) { throw InputError(message); }

// --continuation-option NAME=VALUE: the step control of RunContinuation (continuation.hpp).
void SetContinuationOption(ContinuationOptions* options, const std::string& name, const std::string& text) {
  const double v = ParseNumber(text, "--continuation-option " + name);
  std::map<std::string, double*> reals = {{"initial_step", &options->initial_step},
                                          {"min_step", &options->min_step},
                                          {"max_step", &options->max_step},
                                          {"growth_factor", &options->growth_factor},
                                          {"reduction_factor", &options->reduction_factor}};
  std::map<std::string, int*> integers = {{"quick_iterations", &options->quick_iterations},
                                          {"max_solves", &options->max_solves}};
  if (auto it = reals.find(name); it != reals.end()) {
    *it->second = v;
  } else if (auto jt = integers.find(name); jt != integers.end()) {
    if (v != std::floor(v)) BadArgument("--continuation-option " + name + " needs an integer, got '" + text + "'");
    *jt->second = static_cast<int>(v);
  } else {
    std::string names;
    for (const auto& entry : reals) names += (names.empty() ? "" : ", ") + entry.first;
    for (const auto& entry : integers) names += ", " + entry.first;
    BadArgument("unknown --continuation-option '" + name + "' (one of: " + names + ")");
  }
  std::string why;
  if (!options->IsValid(&why)) BadArgument("--continuation-option " + name + "=" + text + ": " + why);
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
      a.data.push_back(ParseDataArgument(value()));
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

// Refuses a mesh the machine cannot hold (Discretisation::Estimate against the memory the kernel
// reports available) or that overflows 32-bit indices, before the mesh is built.
void CheckMeshSize(const MeshSpec& spec, const Problem& problem) {
  double intervals = spec.intervals;
  if (!spec.segments.empty()) {
    intervals = 0;
    for (const auto& seg : spec.segments) intervals += seg.intervals;
  }
  const Discretisation::SizeEstimate e = Discretisation::Estimate(problem, intervals);
  auto gib = [](double bytes) {
    std::ostringstream s;
    s.precision(3);
    s << bytes / (1024.0 * 1024.0 * 1024.0) << " GiB";
    return s.str();
  };
  const std::string what = "a mesh of " + std::to_string(static_cast<long long>(intervals)) + " intervals (" +
                           std::to_string(static_cast<long long>(e.unknowns)) + " unknowns, about " +
                           std::to_string(static_cast<long long>(e.jacobian_nonzeros)) + " Jacobian entries)";
  if (e.unknowns > 2147483647.0 || e.jacobian_nonzeros > 2147483647.0)
    throw InputError(what + " exceeds the 32-bit index range of the sparse Jacobian");
  double available = 0.0;  // MemAvailable of /proc/meminfo, else the physical memory
  std::ifstream meminfo("/proc/meminfo");
  for (std::string key; meminfo >> key;) {
    double kib = 0.0;
    meminfo >> kib;
    if (key == "MemAvailable:") available = kib * 1024.0;
    meminfo.ignore(256, '\n');
  }
  if (!(available > 0.0)) available = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
  if (available > 0.0 && e.bytes > available)
    throw InputError(what + " needs about " + gib(e.bytes) + " (estimate), more than the " + gib(available) +
                     " of memory available: use fewer intervals");
}

MeshSpec ToMeshSpec(const symbolic::MeshSetting& s, int override_intervals) {
  MeshSpec spec;
  spec.intervals = override_intervals > 0 ? override_intervals : s.intervals;
  spec.grading = s.grading;
  spec.grading_ends = GradingEndsFromString(s.grading_ends);
  if (override_intervals <= 0)
    for (const auto& seg : s.segments) {
      MeshSegment m;
      m.to = seg.to;
      m.intervals = seg.intervals;
      m.grading = seg.grading;
      m.grading_ends = GradingEndsFromString(seg.grading_ends);
      spec.segments.push_back(m);
    }
  return spec;
}

bool OutputHoldsResults(const fs::path& dir) {
  for (const char* f : {"solution.csv", "summary.json", "solution_midpoints.csv", "iterations.log"})
    if (fs::exists(dir / f)) return true;
  return false;
}

// The backend of --solver with --max-iterations, --tol, --restricted and every --solver-option
// applied (in that order); nullptr with *why for an unknown or unavailable solver or a bad option.
std::unique_ptr<SolverBackend> MakeSolveBackend(const SolveArgs& args, std::string* why) {
  std::unique_ptr<SolverBackend> backend = MakeBackend(args.solver, why);
  if (!backend) return nullptr;
  std::string reason;
  if (!backend->Available(&reason)) {
    *why = "solver '" + args.solver + "' is not available: " + reason + " (costate solvers lists the backends)";
    return nullptr;
  }
  const bool newton = args.solver == "newton";
  if ((args.tol_given || args.restricted) && !newton) {
    *why = std::string(args.tol_given ? "--tol" : "--restricted") + " sets an option of the newton solver; for '" + args.solver +
           "' use --solver-option (costate solvers " + args.solver + " lists its options)";
    return nullptr;
  }
  if (args.max_iterations_given || newton) {
    if (!backend->SetOption("max_iterations", std::to_string(args.max_iterations), why)) return nullptr;
  }
  if (newton) {
    if (!backend->SetOption("tolerance", FormatExactDouble(args.tol), why)) return nullptr;
    if (args.restricted && !backend->SetOption("restricted", "true", why)) return nullptr;
  }
  for (const auto& [name, value] : args.solver_options)
    if (!backend->SetOption(name, value, why)) return nullptr;
  return backend;
}

bool SamePath(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::exists(a) && fs::exists(b) && fs::equivalent(a, b, ec);
}

}  // namespace

int Solve(const std::vector<std::string>& raw_args) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  SolveArgs args;
  try {
    args = ParseSolveArgs(raw_args);
  } catch (const InputError& e) {
    std::cerr << "costate solve: " << e.what() << "\n";
    return kExitBadInput;
  }
  std::string backend_why;
  std::unique_ptr<SolverBackend> backend = MakeSolveBackend(args, &backend_why);
  if (!backend) {
    std::cerr << "costate solve: " << backend_why << "\n";
    return kExitBadInput;
  }
  if (!fs::exists(args.model)) {
    std::cerr << "costate solve: " << args.model << ": error: no such model file\n";
    return kExitBadInput;
  }

  symbolic::ModelSettings settings;
  symbolic::BuildResult build;
  std::unique_ptr<Discretisation> disc;
  std::vector<double> z;
  fs::path outdir;
  Discretisation::DataTables direct_data;
  std::vector<double> initial_constants;
  std::string start_used = args.guess.empty() ? "guess" : "file";  // or "direct", "guess (least-squares costates)", ...
  std::vector<std::string> start_notes;
  try {
    settings = symbolic::ReadSettings(args.model);
    outdir = args.output.empty() ? fs::path("out") / settings.name : fs::path(args.output);
    if (OutputHoldsResults(outdir) && !args.force) {
      std::cerr << "costate solve: " << outdir.string()
                << " already holds results; choose another -o OUTDIR or pass --force to overwrite\n";
      return kExitBadInput;
    }
    if (!args.guess.empty() && SamePath(args.guess, outdir / "solution.csv")) {
      std::cerr << "costate solve: the guess " << args.guess << " would be overwritten by the results; copy it or choose another -o OUTDIR\n";
      return kExitBadInput;
    }
    symbolic::BuildOptions build_options;
    build_options.cache_dir = args.cache;
    build = symbolic::BuildPlugin(args.model, build_options);
    if (!build.cache_note.empty()) std::cerr << "costate solve: " << build.cache_note << "\n";
    if (!args.quiet)
      std::cout << "model " << build.model_name << " (hash " << build.hash << "): "
                << (build.from_cache ? "plugin from cache" : "generated and compiled") << "\n";
    Problem problem = Problem::Load(build.plugin_path, build.hash);

    Discretisation::DataTables data = LoadDataTables(problem.DataNames(), settings.data, args.model, args.data, args.interpolation);

    // `domain: [0, L]`: the mesh ends at L's value, --set L=... included (an unknown --set name is
    // reported by SetConstant below).
    std::vector<double> constants = problem.DefaultConstants();
    for (const auto& [name, value] : args.set)
      if (const int i = problem.FindConstant(name); i >= 0) constants[i] = value;
    const MeshSpec mesh_spec = ToMeshSpec(settings.mesh, args.mesh);
    CheckMeshSize(mesh_spec, problem);
    Mesh mesh = Mesh::Build(mesh_spec, problem.MeshBegin(), problem.MeshEnd(constants));
    // The direct transcription (--start direct or auto, --solver ipopt) needs the tables the
    // Discretisation keeps.
    direct_data = args.start != "guess" || args.solver == "ipopt" ? data : Discretisation::DataTables();
    if (auto* ipopt = dynamic_cast<IpoptBackend*>(backend.get())) ipopt->SetDataTables(direct_data);
    disc = std::make_unique<Discretisation>(problem, mesh, std::move(data));
    for (const auto& [name, value] : args.set) disc->SetConstant(name, value);
    initial_constants = disc->Constants();

    if (args.start == "direct") {  // Ipopt on a coarser mesh (direct_command.cpp)
      bool solved = false;
      z = DirectGuessUnknowns(*disc, direct_data, &start_notes, &solved);
      start_used = solved ? "direct" : "guess";
      if (!args.quiet)
        for (const auto& note : start_notes) std::cout << "guess: " << note << "\n";
    } else if (args.guess.empty()) {
      z = disc->InitialGuess();
    } else {
      if (!fs::exists(args.guess)) throw InputError("guess file " + args.guess + " does not exist");
      std::vector<std::string> notes;
      Solution previous = Solution::ReadCsv(args.guess, disc->GetProblem(), &notes);
      // The boundary parameters are not columns of the CSV: take them from the summary.json
      // written beside it by the same model, so a converged solution restarts converged.
      const fs::path summary_path = fs::path(args.guess).parent_path() / "summary.json";
      if (disc->GetProblem().NumParams() > 0 && fs::exists(summary_path)) {
        const Json summary = ReadJsonFile(summary_path);
        const Json* model = summary.Find("model");
        const Json* name = model ? model->Find("name") : nullptr;
        if (name && name->type == Json::Type::kString && name->string == disc->GetProblem().Name()) {
          previous.rho = ParametersFromSummary(summary, disc->GetProblem().ParamNames());
          if (!previous.rho.empty()) notes.push_back("boundary parameters from " + summary_path.string());
        }
      }
      z = disc->UnknownsFrom(previous, &notes);
      if (!args.quiet)
        for (const auto& note : notes) std::cout << "guess: " << note << "\n";
    }
    MassMatrixCheck mass = disc->CheckMassMatrix(z.data());
    if (!mass.ok) throw InputError(mass.message);
  } catch (const symbolic::ModelError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "costate solve: " << e.what() << "\n";
    return kExitBadInput;
  }
  const double setup_seconds = std::chrono::duration<double>(Clock::now() - start).count();

  // ---- solve: continuation phases (model file or command line), then the final constants ----
  std::error_code ec;
  fs::create_directories(outdir, ec);
  if (ec) {
    std::cerr << "costate solve: cannot create " << outdir.string() << ": " << ec.message() << "\n";
    return kExitBadInput;
  }
  // Results from before (--force) go first: a run killed before it writes its own never leaves an
  // old summary.json beside a new solution.csv.
  for (const char* f : {"summary.json", "solution.csv", "solution_midpoints.csv"}) fs::remove(outdir / f, ec);
  std::ofstream log_file(outdir / "iterations.log");
  TeeBuffer tee(args.quiet ? nullptr : std::cout.rdbuf(), log_file.rdbuf());
  std::ostream log(&tee);

  backend->SetLog(&log, args.trace ? 2 : 1);
  SolveResult last;
  last.backend = backend->Name();
  // Where the time of the whole run went (every solve of every start and continuation step; the
  // backend's details name the linear-algebra parts where it has them).
  struct RunTimings {
    double evaluation = 0.0, solver = 0.0, factorisation = 0.0, linear_solve = 0.0;
  } run_timings;
  auto solve_once = [&](std::vector<double>* zs) {
    last = backend->Solve(*disc, zs);
    run_timings.evaluation += last.timings.evaluation;
    run_timings.solver += last.timings.solver;
    for (const auto& [name, value] : last.details) {
      if (name == "factorisation_seconds") run_timings.factorisation += value;
      if (name == "linear_solve_seconds") run_timings.linear_solve += value;
    }
  };

  std::vector<ContinuationPhase> phases;
  if (!args.continuation.empty()) {
    phases.push_back({"command line", args.continuation});
  } else if (!args.no_continuation) {
    for (const auto& p : settings.continuation) {
      ContinuationPhase phase;
      phase.name = p.name;
      phase.initial_step = p.step;
      for (const auto& b : p.blends) {
        ContinuationParameter cp;
        cp.name = b.constant;
        cp.start = b.start;
        cp.end = b.end;
        cp.blend = b.geometric ? Blend::kGeometric : Blend::kLinear;
        phase.parameters.push_back(cp);
      }
      phases.push_back(phase);
    }
  }
  g_interrupted = false;
  g_timed_out = false;
  CatchInterrupts(args.time_limit);
  disc->SetInterruptFlag(&g_interrupted);
  const auto solve_start = Clock::now();
  bool converged = false;
  std::string message;
  ContinuationSummary continuation;
  int iterations = 0;  // of every attempt
  // One solve from *zz: the continuation phases (or one backend solve), then the final constants.
  auto attempt = [&](std::vector<double>* zz, const std::vector<ContinuationPhase>& phases) {
    continuation = ContinuationSummary();
    if (!phases.empty()) {
      ContinuationOptions copt;
      for (const auto& [name, value] : args.continuation_options) SetContinuationOption(&copt, name, value);
      copt.print_level = 1;
      copt.log = &log;
      ContinuationCallbacks callbacks;
      callbacks.set_parameter = [&](const std::string& name, double value, std::string* why) {
        try {
          disc->SetConstant(name, value);
          return true;
        } catch (const std::exception& e) {
          *why = e.what();
          return false;
        }
      };
      callbacks.solve_from = [&](std::vector<double>* zs) {
        solve_once(zs);
        SolveOutcome outcome;
        outcome.converged = last.Converged();
        outcome.iterations = last.iterations;
        if (!outcome.converged) outcome.message = last.message;
        return outcome;
      };
      continuation = RunContinuation(copt, phases, callbacks, zz);
      converged = continuation.Completed() && last.Converged();
      message = continuation.Completed() ? last.message : continuation.message;
      iterations += continuation.total_iterations;
    } else {
      solve_once(zz);
      converged = last.Converged();
      message = last.message;
      iterations += last.iterations;
    }
  };
  attempt(&z, phases);
  // --start auto (method.md section 3, "Starts"): when the solve from the model's guess fails, the
  // model's guess with least-squares costates, then both starts under the other globalisations of
  // the Newton (Deuflhard's strict monotonicity test everywhere; a first damping of 0.01), then
  // with the inner-Newton controls regularised (control_regularisation from 1 to 0 ahead of the
  // model's continuation), then from the direct transcription on a coarse mesh; each at the first
  // solve's constants.
  const bool fall_back = !converged && args.start == "auto" && args.guess.empty() && !g_interrupted;
  const std::vector<double> z_first = fall_back ? z : std::vector<double>();
  int attempt_start = 0;  // iterations before the current attempt
  auto record_failure = [&](const std::string& what, const std::string& next) {
    start_notes.push_back(what + " failed (" + ToString(last.status) + " after " + std::to_string(iterations - attempt_start) +
                          " iterations: " + message + ")");
    log << "start: " << start_notes.back() << "; " << next << "\n";
    attempt_start = iterations;
    disc->SetConstants(initial_constants);
  };
  std::string tried = "the solve from the model's guess";
  // The model's two starts: its guess, and its guess with the costates replaced by the
  // least-squares costates of the guessed states and controls (Discretisation::EstimateCostates).
  // The later attempts try each start that got past its first iterate.
  const bool first_started = iterations > 0;
  bool estimated = false, estimated_started = false;
  auto model_start = [&](bool with_estimate) {
    std::vector<double> zs = disc->InitialGuess();
    if (with_estimate) disc->EstimateCostates(&zs);
    return zs;
  };
  auto label = [&](bool with_estimate, const std::string& what) {
    const std::string estimate = with_estimate ? "least-squares costates" : "";
    return "guess (" + estimate + (!estimate.empty() && !what.empty() ? ", " : "") + what + ")";
  };
  if (fall_back && disc->GetProblem().NumControls() > 0) {
    std::vector<double> z_estimated = disc->InitialGuess();
    const EvalStatus st = disc->EstimateCostates(&z_estimated);
    if (st.ok()) {
      record_failure(tried, "the model's guess again with least-squares costates");
      tried = "the solve with least-squares costates";
      estimated = true;
      z = std::move(z_estimated);
      attempt(&z, phases);
      estimated_started = iterations > attempt_start;
      if (converged) start_used = label(true, "");
    } else {
      log << "start: no least-squares costates: " << st.message << "\n";
    }
  }
  if (!converged && fall_back && !g_interrupted && args.solver == "newton") {
    const std::vector<std::pair<std::string, std::string>> user = backend->OptionValues();
    auto restore = [&] {
      std::string why;
      for (const auto& [name, value] : user) backend->SetOption(name, value, &why);
    };
    for (const auto& [option, value] : std::vector<std::pair<std::string, std::string>>{{"relaxed_acceptance", "1"}, {"initial_damping", "0.01"}})
      for (const bool with_estimate : {false, true}) {
        // Another globalisation cannot help a solve that could not even start (controls undefined).
        if (converged || g_interrupted || !(with_estimate ? estimated_started : first_started)) continue;
        const std::string what = option + " = " + value;
        record_failure(tried, "the model's guess again" + std::string(with_estimate ? " with least-squares costates" : "") +
                                  " and the Newton option " + what);
        tried = "the solve with " + std::string(with_estimate ? "least-squares costates and " : "") + what;
        std::string why;
        if (!backend->SetOption(option, value, &why)) continue;
        z = model_start(with_estimate);
        attempt(&z, phases);
        restore();
        if (converged) start_used = label(with_estimate, what);
      }
  }
  if (!converged && fall_back && !g_interrupted && disc->GetProblem().FindConstant(symbolic::kControlRegularisation) >= 0) {
    record_failure(tried, "the model's guess again" + std::string(estimated ? " with least-squares costates" : "") +
                              " and the controls regularised");
    tried = "the solve with " + std::string(estimated ? "least-squares costates and " : "") + "the controls regularised";
    z = model_start(estimated);
    std::vector<ContinuationPhase> regularised = {
        {"regularised controls", {{symbolic::kControlRegularisation, 1.0, 1e-6, Blend::kGeometric}}},
        {"regularisation off", {{symbolic::kControlRegularisation, 1e-6, 0.0, Blend::kLinear}}, 1.0}};
    regularised.insert(regularised.end(), phases.begin(), phases.end());
    attempt(&z, regularised);
    if (converged) start_used = label(estimated, "regularised controls");
  }
  if (!converged && fall_back && !g_interrupted) {
    record_failure(tried, "starting again from the direct transcription");
    bool have_direct = false;
    std::vector<std::string> notes;
    z = DirectGuessUnknowns(*disc, direct_data, &notes, &have_direct);
    for (const auto& note : notes) log << "guess: " << note << "\n";
    start_notes.insert(start_notes.end(), notes.begin(), notes.end());
    if (have_direct) {
      start_used = "direct";
      attempt(&z, phases);
    } else {
      z = z_first;  // no direct start: the first attempt's last iterate is the result
    }
  }
  DisarmTimeLimit();
  const bool interrupted = g_interrupted && !converged;
  const bool timed_out = interrupted && g_timed_out;
  disc->SetInterruptFlag(nullptr);  // the results below evaluate the last iterate
  if (timed_out) {
    std::ostringstream limit;
    limit << args.time_limit;
    message = "the time limit of " + limit.str() + " s was reached after " + std::to_string(iterations) + " iterations";
  } else if (interrupted) {
    message = "interrupted by a signal (SIGINT or SIGTERM) after " + std::to_string(iterations) + " iterations";
  }
  const double solve_seconds = std::chrono::duration<double>(Clock::now() - solve_start).count();
  log << (converged ? "converged" : "NOT converged") << (message.empty() ? "" : ": " + message) << "\n";
  log.flush();

  // ---- results: always written, also for a failed solve (the last iterate) ----
  Solution solution;
  ObjectiveValue objective;
  std::vector<double> sensitivity;
  EvalStatus st = disc->MakeSolution(z.data(), &solution);
  try {
    solution.WriteCsv((outdir / "solution.csv").string(), (outdir / "solution_midpoints.csv").string());
  } catch (const std::exception& e) {
    std::cerr << "costate solve: " << e.what() << "\n";
    return kExitBadInput;
  }
  EvalStatus obj_status = disc->Objective(z.data(), &objective);
  EvalStatus sens_status = converged ? disc->Sensitivity(z.data(), &sensitivity) : EvalStatus{};
  // The minimum principle at the final iterate (the backend has already refused a root that fails it).
  const MinimumPrincipleCheck minimum = disc->CheckMinimumPrinciple(z.data());
  const bool rejected = last.status == SolveStatus::kRootRejected;
  const std::string status = converged                ? "converged"
                             : timed_out               ? "time limit reached"
                             : interrupted             ? "interrupted"
                             : rejected && !minimum.ok ? "minimum principle violated"
                             : rejected                ? "not a solution"
                                                       : "not converged";

  const Problem& problem = disc->GetProblem();
  JsonWriter j;
  j.BeginObject();
  j.Field("status", status);
  j.Field("solver_status", ToString(last.status));
  j.Field("message", converged ? std::string("converged") : message);
  j.BeginObject("model").Field("name", problem.Name()).Field("file", args.model).Field("hash", problem.Hash())
      .Field("plugin", build.plugin_path).EndObject();
  j.BeginObject("objective");
  if (obj_status.ok())
    j.Field("total", objective.total).Field("integral", objective.integral).Field("penalty", objective.penalty)
        .Field("initial", objective.initial).Field("final", objective.final_value);
  else
    j.Field("error", obj_status.message);
  j.EndObject();
  if (problem.FreeFinal()) j.Field("final_value_of_" + problem.Independent(), z[disc->NodeOffset(disc->NumIntervals()) + problem.NumStates() - 1]);
  j.BeginObject("parameters");
  for (int k = 0; k < problem.NumParams(); ++k) j.Field(problem.ParamNames()[k], z[disc->ParamOffset() + k]);
  j.EndObject();
  j.BeginObject("constants");
  for (int k = 0; k < problem.NumConstants(); ++k) j.Field(problem.Constants()[k].name, disc->Constants()[k]);
  j.EndObject();
  j.BeginObject("sensitivity_dJ_dc");
  if (sens_status.ok())
    for (size_t k = 0; k < sensitivity.size(); ++k) j.Field(problem.Constants()[k].name, sensitivity[k]);
  j.EndObject();
  j.BeginObject("mesh").Field("intervals", disc->NumIntervals()).Field("unknowns", disc->Size())
      .Field("jacobian_nonzeros", disc->JacobianPattern().nnz()).EndObject();
  j.BeginArray("continuation");
  for (const auto& s : continuation.steps)
    j.BeginObject().Field("phase", continuation.phases.size() > static_cast<size_t>(s.phase) ? continuation.phases[s.phase].name : "")
        .Field("s", s.s).Field("converged", s.converged).Field("iterations", s.iterations).EndObject();
  j.EndArray();
  j.Field("total_iterations", iterations);
  j.BeginObject("start").Field("requested", args.guess.empty() ? args.start : "file").Field("used", start_used);
  j.BeginArray("notes");
  for (const auto& note : start_notes) j.Value(note);
  j.EndArray();
  j.EndObject();
  // The smallest eigenvalue of d2H/du2 over the mesh (Legendre-Clebsch) and where it occurs.
  j.BeginObject("minimum_principle").Field("satisfied", minimum.ok);
  if (problem.NumControls() > 0 && minimum.interval >= 0)
    j.Field("min_eigenvalue_d2H_du2", minimum.min_eigenvalue).Field("interval", minimum.interval)
        .Field("at_" + problem.Independent(), minimum.z).Field("control", minimum.control)
        .Field("violating_intervals", static_cast<int>(minimum.violating.size()));
  if (!minimum.ok) j.Field("message", minimum.message);
  j.EndObject();
  // The backend of the last solve: our status beside its own code, the options used, its figures.
  j.BeginObject("solver")
      .Field("name", backend->Name())
      .Field("status", ToString(last.status))
      .Field("backend_code", last.backend_code)
      .Field("backend_code_name", last.backend_code_name)
      .Field("message", last.message)
      .Field("iterations", last.iterations)
      .Field("residual_evaluations", last.residual_evaluations)
      .Field("jacobian_evaluations", last.jacobian_evaluations)
      .Field("initial_scaled_residual", last.initial_scaled_residual)
      .Field("final_scaled_residual", last.final_scaled_residual);
  j.BeginObject("options");
  for (const auto& [name, value] : backend->OptionValues()) j.Field(name, value);
  j.EndObject();
  j.BeginObject("details");
  for (const auto& [name, value] : last.details) j.Field(name, value);
  j.EndObject();
  j.EndObject();
  j.BeginObject("timings_seconds").Field("setup", setup_seconds).Field("generate", build.generate_seconds)
      .Field("compile", build.compile_seconds).Field("solve", solve_seconds)
      .Field("evaluation", run_timings.evaluation).Field("solver", run_timings.solver)
      .Field("factorisation", run_timings.factorisation).Field("linear_solve", run_timings.linear_solve).EndObject();
  // Peak resident memory of this process (the compiler runs as a child and is not counted).
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  j.Field("peak_memory_mb", static_cast<double>(usage.ru_maxrss) / 1024.0);
  j.EndObject();
  try {
    WriteFileAtomically((outdir / "summary.json").string(), j.str());
  } catch (const OutputError& e) {
    std::cerr << "costate solve: " << e.what() << "\n";
    return kExitBadInput;
  }

  if (!args.quiet) {
    if (obj_status.ok()) std::cout << "objective " << objective.total << " (penalty part " << objective.penalty << ")\n";
    std::cout << "results in " << outdir.string() << "/ (solution.csv, summary.json, iterations.log)\n";
  }
  if (!st.ok()) std::cerr << "costate solve: the controls of the last iterate are NaN in solution.csv: " << st.message << "\n";
  if (!converged) std::cerr << "costate solve: " << status << ": " << message << "\n";
  // --verify: the same checks as `costate verify --shooting|--direct OUTDIR` on the files just written.
  int verdict = kExitConverged;
  if (converged)
    for (const std::string& kind : args.verify) {
      std::vector<std::string> verify_args = {"--" + kind, outdir.string()};
      if (!args.model.empty()) verify_args.insert(verify_args.end(), {"--model", args.model});
      const int rc = Verify(verify_args);
      if (rc != kExitConverged) verdict = kExitNotConverged;
    }
  return converged ? verdict : kExitNotConverged;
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
