// The run API (run.hpp): model -> mesh, tables, discretisation, backend, start -> continuation and
// the start fall-backs (method.md section 3, "Starts"; section 5, continuation) -> Summary.
#include "costate/run/run.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <ostream>
#include <sstream>
#include <thread>

#include "costate/registry/registry.hpp"
#include "costate/errors.hpp"
#include "costate/ipopt/direct_transcription.hpp"
#include "costate/run/tee_stream.hpp"

namespace costate {

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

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

// The unknowns of the direct start: Ipopt on every 4th node of disc's mesh (every 2nd below 40
// intervals, the mesh itself below 20) with disc's constants, its states and the costates
// recovered from the multipliers interpolated onto disc's mesh (Discretisation::UnknownsFrom,
// which also sets the control warm starts). When Ipopt fails (or is not built in) disc's
// InitialGuess(), with a note saying why; the notes also get Ipopt's summary line.
std::vector<double> DirectStart(Discretisation& disc, std::vector<std::string>* notes, bool* solved) {
  const int N = disc.NumIntervals();
  const int factor = N >= 40 ? 4 : N >= 20 ? 2 : 1;
  DirectOptions options;
  options.tolerance = 1e-8;
  DirectResult result;
  const Mesh coarse = CoarsenMesh(disc.GetMesh(), factor);
  Solution guess = DirectGuess(disc.GetProblem(), coarse, options, disc.Tables(), disc.Constants(), &result);
  *solved = result.Converged();
  if (result.Converged()) {
    notes->push_back("direct guess on " + std::to_string(coarse.Intervals()) + " intervals: " + result.BriefReport());
    return disc.UnknownsFrom(guess, notes);
  }
  notes->push_back("direct guess failed (" + result.BriefReport() + "): starting from the model's guess");
  return disc.InitialGuess();
}

// Stops the discretisation's evaluations (through `stop`) when the caller's flag is set or the
// time limit has passed; polls, so that a flag set in a signal handler needs nothing else.
class Watchdog {
 public:
  Watchdog(const std::atomic<bool>* external, double time_limit, std::atomic<bool>* stop) : external_(external), stop_(stop) {
    if (!external && !(time_limit > 0.0)) return;
    const auto deadline = time_limit > 0.0 ? Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                                std::chrono::duration<double>(time_limit))
                                           : Clock::time_point::max();
    thread_ = std::thread([this, deadline] {
      std::unique_lock<std::mutex> lock(mutex_);
      while (!done_) {
        if (external_ && external_->load()) {
          stop_->store(true);
          return;
        }
        if (Clock::now() >= deadline) {
          timed_out_ = true;
          stop_->store(true);
          return;
        }
        wake_.wait_for(lock, std::chrono::milliseconds(20));
      }
    });
  }
  ~Watchdog() { Disarm(); }
  void Disarm() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  bool TimedOut() const { return timed_out_; }

 private:
  const std::atomic<bool>* external_;
  std::atomic<bool>* stop_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::atomic<bool> timed_out_{false};
  std::thread thread_;
};

}  // namespace

const char* ToString(Start start) {
  switch (start) {
    case Start::kAuto: return "auto";
    case Start::kGuess: return "guess";
    case Start::kDirect: return "direct";
  }
  return "?";
}

std::unique_ptr<SolverBackend> MakeConfiguredBackend(const std::string& solver,
                                                     const std::vector<std::pair<std::string, std::string>>& options) {
  std::string why;
  std::unique_ptr<SolverBackend> backend = MakeBackend(solver, &why);
  if (!backend) throw InputError(why);
  std::string reason;
  if (!backend->Available(&reason))
    throw InputError("solver '" + solver + "' is not available: " + reason + " (costate solvers lists the backends)");
  for (const auto& [name, value] : options)
    if (!backend->SetOption(name, value, &why)) throw InputError(why);
  return backend;
}

std::vector<ContinuationPhase> ModelContinuation(const Model& model) {
  std::vector<ContinuationPhase> phases;
  for (const auto& p : model.Settings().continuation) {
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
  return phases;
}

std::vector<ContinuationPhase> ContinuationFromGuess(const std::vector<std::pair<std::string, double>>& from,
                                                     const std::vector<std::pair<std::string, double>>& to) {
  ContinuationPhase phase;
  phase.name = "from the guess's constants";
  phase.initial_step = 1.0;
  phase.min_step = 1.0 / 16;
  for (const auto& [name, end] : to) {
    const auto it = std::find_if(from.begin(), from.end(), [&](const auto& c) { return c.first == name; });
    if (it == from.end() || it->second == end) continue;
    ContinuationParameter p;
    p.name = name;
    p.start = it->second;
    p.end = end;
    // A positive constant changed by more than a factor 10 (a penalty's epsilon) in equal ratios.
    const double ratio = p.start * p.end > 0 ? std::max(p.start / p.end, p.end / p.start) : 0.0;
    p.blend = p.start > 0 && ratio > 10 ? Blend::kGeometric : Blend::kLinear;
    phase.parameters.push_back(p);
  }
  if (phase.parameters.empty()) return {};
  return {phase};
}

struct Run::Impl {
  Impl(const Model& m, RunOptions o) : model(m), options(std::move(o)) {}

  Model model;
  RunOptions options;
  std::shared_ptr<SolverBackend> backend;
  std::unique_ptr<Discretisation> disc;
  std::vector<double> z_start;
  std::vector<double> initial_constants;
  std::vector<ContinuationPhase> phases;        // of the first attempt (from the guess, if any)
  std::vector<ContinuationPhase> model_phases;  // of the attempts from the model's guess
  std::string start_used;
  std::vector<std::string> guess_notes;   // how the start was made, written to the log when the solve starts
  std::vector<std::string> direct_notes;  // of the direct start, also in the summary's start notes
  double setup_seconds = 0.0;

  // State of one Solve().
  std::vector<double> z;
  SolveResult last;
  ContinuationSummary continuation;
  bool converged = false;
  std::string message;
  int iterations = 0;  // of every attempt
  int attempt_start = 0;  // iterations before the current attempt
  std::vector<std::string> start_notes;
  Summary::Timings timings;
  std::atomic<bool> stop{false};
  std::ostream* log = nullptr;  // the caller's log and progress together
  std::ostream* progress = nullptr;

  void Setup();
  std::vector<double> ModelGuess(bool with_estimate, EvalStatus* estimate_status = nullptr);
  void SolveOnce(std::vector<double>* zs);
  void Attempt(std::vector<double>* zz, const std::vector<ContinuationPhase>& attempt_phases);
  void FromModelGuess();
  void FallBacks();
  RunResult Finish(bool timed_out);
  void Note(const std::string& line) const {
    if (options.log) *options.log << line << "\n";
    if (options.progress) *options.progress << line << "\n";
  }
};

void Run::Impl::Setup() {
  const auto start = Clock::now();
  if (options.backend) {
    std::string why;
    if (!options.backend->Available(&why))
      throw InputError("solver '" + std::string(options.backend->Name()) + "' is not available: " + why);
    backend = options.backend;
  } else {
    backend = MakeConfiguredBackend(options.solver, options.solver_options);
  }
  const Problem& problem = model.GetProblem();
  Discretisation::DataTables tables = LoadDataTables(model, options.data, options.interpolation, options.tables);

  // `domain: [0, L]`: the mesh ends at L's value, a set L included (an unknown name is reported by
  // SetConstant below).
  std::vector<double> constants = problem.DefaultConstants();
  for (const auto& [name, value] : options.constants)
    if (const int i = problem.FindConstant(name); i >= 0) constants[i] = value;
  const MeshSpec mesh_spec = ToMeshSpec(model.Settings().mesh, options.intervals);
  CheckMeshSize(mesh_spec, problem);
  Mesh mesh = Mesh::Build(mesh_spec, problem.MeshBegin(), problem.MeshEnd(constants));
  disc = std::make_unique<Discretisation>(problem, mesh, std::move(tables));
  for (const auto& [name, value] : options.constants) disc->SetConstant(name, value);
  initial_constants = disc->Constants();
  model_phases = options.continuation ? *options.continuation : ModelContinuation(model);

  if (options.guess) {
    start_used = options.guess_origin;
    z_start = disc->UnknownsFrom(*options.guess, &guess_notes);
  } else if (options.start == Start::kDirect) {  // Ipopt on a coarser mesh
    bool solved = false;
    z_start = DirectStart(*disc, &direct_notes, &solved);
    guess_notes = direct_notes;
    start_used = solved ? "direct" : "guess";
  } else {
    start_used = "guess";
    z_start = ModelGuess(false);
  }
  MassMatrixCheck mass = disc->CheckMassMatrix(z_start.data());
  if (!mass.ok) throw InputError(mass.message);
  phases = model_phases;
  if (options.guess && options.guess_constants && !options.continuation) {
    std::vector<std::pair<std::string, double>> to;
    for (int k = 0; k < problem.NumConstants(); ++k) to.push_back({problem.Constants()[k].name, disc->Constants()[k]});
    phases = ContinuationFromGuess(*options.guess_constants, to);
  }
  std::string why;
  if (!options.continuation_options.IsValid(&why)) throw InputError("continuation options: " + why);
  setup_seconds = model.LoadSeconds() + SecondsSince(start);
}

// The model's guess (and, with_estimate, its least-squares costates) at the constants of the first
// problem its continuation solves: a guess may use a continued constant (a target blended from
// near the start), and evaluated at the final value it would not be near that first problem.
std::vector<double> Run::Impl::ModelGuess(bool with_estimate, EvalStatus* estimate_status) {
  disc->SetConstants(initial_constants);  // a failed attempt may have left them mid-continuation
  if (!model_phases.empty())
    for (const ContinuationParameter& p : model_phases.front().parameters)
      if (disc->GetProblem().FindConstant(p.name) >= 0) disc->SetConstant(p.name, p.ValueAt(0.0));
  std::vector<double> zs = disc->InitialGuess();
  if (with_estimate) {
    const EvalStatus st = disc->EstimateCostates(&zs);
    if (estimate_status) *estimate_status = st;
  }
  disc->SetConstants(initial_constants);
  return zs;
}

void Run::Impl::SolveOnce(std::vector<double>* zs) {
  last = backend->Solve(*disc, zs);
  timings.evaluation += last.timings.evaluation;
  timings.solver += last.timings.solver;
  for (const auto& [name, value] : last.details) {
    if (name == "factorisation_seconds") timings.factorisation += value;
    if (name == "linear_solve_seconds") timings.linear_solve += value;
  }
}

// One solve from *zz: the continuation phases (or one backend solve), then the final constants.
void Run::Impl::Attempt(std::vector<double>* zz, const std::vector<ContinuationPhase>& attempt_phases) {
  continuation = ContinuationSummary();
  if (attempt_phases.empty()) {
    SolveOnce(zz);
    converged = last.Converged();
    message = last.message;
    iterations += last.iterations;
    if (options.progress) *options.progress << last.BriefReport() << "\n";
    return;
  }
  ContinuationOptions copt = options.continuation_options;
  copt.print_level = 1;
  copt.log = log;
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
    SolveOnce(zs);
    SolveOutcome outcome;
    outcome.converged = last.Converged();
    outcome.iterations = last.iterations;
    if (!outcome.converged) outcome.message = last.message;
    return outcome;
  };
  // The problems on the path to ContinuationOptions::path_tolerance, the final one to the
  // backend's own tolerance (newton: both are scaled corrections).
  std::string final_tolerance;
  if (std::string(backend->Name()) == "newton" && copt.path_tolerance > 0.0)
    for (const auto& [name, value] : backend->OptionValues())
      if (name == "tolerance" && std::stod(value) < copt.path_tolerance) final_tolerance = value;
  if (!final_tolerance.empty()) {
    const std::string path_tolerance = FormatExactDouble(copt.path_tolerance);
    callbacks.before_solve = [&, path_tolerance](bool on_path) {
      std::string ignored;
      backend->SetOption("tolerance", on_path ? path_tolerance : final_tolerance, &ignored);
    };
  }
  continuation = RunContinuation(copt, attempt_phases, callbacks, zz);
  if (!final_tolerance.empty()) {
    std::string ignored;
    backend->SetOption("tolerance", final_tolerance, &ignored);
  }
  converged = continuation.Completed() && last.Converged();
  message = continuation.Completed() ? last.message : continuation.message;
  iterations += continuation.total_iterations;
}

// Start::kAuto with a guess (a warm start): when the solve from it fails, the model's own start with
// its continuation (and then the fall-backs below).
void Run::Impl::FromModelGuess() {
  start_notes.push_back("the solve from the " + options.guess_origin + " failed (" + ToString(last.status) + " after " +
                        std::to_string(iterations - attempt_start) + " iterations: " + message + ")");
  Note("start: " + start_notes.back() + "; the model's guess");
  attempt_start = iterations;
  z = ModelGuess(false);
  Attempt(&z, model_phases);
  if (converged) start_used = "guess";
}

// Start::kAuto (method.md section 3, "Starts"): when the solve from the model's guess fails, the
// model's guess with least-squares costates, then both starts under the other globalisations of
// the Newton (Deuflhard's strict monotonicity test everywhere; a first damping of 0.01), then with
// the inner-Newton controls regularised (control_regularisation from 1 to 0 ahead of the model's
// continuation), then from the direct transcription on a coarse mesh; each at the first solve's
// constants.
void Run::Impl::FallBacks() {
  const std::vector<double> z_first = z;
  auto record_failure = [&](const std::string& what, const std::string& next) {
    start_notes.push_back(what + " failed (" + ToString(last.status) + " after " + std::to_string(iterations - attempt_start) +
                          " iterations: " + message + ")");
    Note("start: " + start_notes.back() + "; " + next);
    attempt_start = iterations;
    disc->SetConstants(initial_constants);
  };
  std::string tried = "the solve from the model's guess";
  // The model's two starts: its guess, and its guess with the costates replaced by the
  // least-squares costates of the guessed states and controls (Discretisation::EstimateCostates).
  // The later attempts try each start that got past its first iterate.
  const bool first_started = iterations > 0;
  bool estimated = false, estimated_started = false;
  auto model_start = [&](bool with_estimate) { return ModelGuess(with_estimate); };
  auto label = [&](bool with_estimate, const std::string& what) {
    const std::string estimate = with_estimate ? "least-squares costates" : "";
    return "guess (" + estimate + (!estimate.empty() && !what.empty() ? ", " : "") + what + ")";
  };
  const bool newton = std::string(backend->Name()) == "newton";
  if (disc->GetProblem().NumControls() > 0) {
    EvalStatus st;
    std::vector<double> z_estimated = ModelGuess(true, &st);
    if (st.ok()) {
      record_failure(tried, "the model's guess again with least-squares costates");
      tried = "the solve with least-squares costates";
      estimated = true;
      z = std::move(z_estimated);
      Attempt(&z, model_phases);
      estimated_started = iterations > attempt_start;
      if (converged) start_used = label(true, "");
    } else if (log) {
      *log << "start: no least-squares costates: " << st.message << "\n";
    }
  }
  if (!converged && !stop && newton) {
    const std::vector<std::pair<std::string, std::string>> user = backend->OptionValues();
    auto restore = [&] {
      std::string why;
      for (const auto& [name, value] : user) backend->SetOption(name, value, &why);
    };
    for (const auto& [option, value] : std::vector<std::pair<std::string, std::string>>{{"relaxed_acceptance", "1"}, {"initial_damping", "0.01"}})
      for (const bool with_estimate : {false, true}) {
        // Another globalisation cannot help a solve that could not even start (controls undefined).
        if (converged || stop || !(with_estimate ? estimated_started : first_started)) continue;
        const std::string what = option + " = " + value;
        record_failure(tried, "the model's guess again" + std::string(with_estimate ? " with least-squares costates" : "") +
                                  " and the Newton option " + what);
        tried = "the solve with " + std::string(with_estimate ? "least-squares costates and " : "") + what;
        std::string why;
        if (!backend->SetOption(option, value, &why)) continue;
        z = model_start(with_estimate);
        Attempt(&z, model_phases);
        restore();
        if (converged) start_used = label(with_estimate, what);
      }
  }
  if (!converged && !stop && disc->GetProblem().FindConstant(symbolic::kControlRegularisation) >= 0) {
    record_failure(tried, "the model's guess again" + std::string(estimated ? " with least-squares costates" : "") +
                              " and the controls regularised");
    tried = "the solve with " + std::string(estimated ? "least-squares costates and " : "") + "the controls regularised";
    z = model_start(estimated);
    std::vector<ContinuationPhase> regularised = {
        {"regularised controls", {{symbolic::kControlRegularisation, 1.0, 1e-6, Blend::kGeometric}}},
        {"regularisation off", {{symbolic::kControlRegularisation, 1e-6, 0.0, Blend::kLinear}}, 1.0}};
    regularised.insert(regularised.end(), model_phases.begin(), model_phases.end());
    Attempt(&z, regularised);
    if (converged) start_used = label(estimated, "regularised controls");
  }
  if (!converged && !stop) {
    record_failure(tried, "starting again from the direct transcription");
    bool have_direct = false;
    std::vector<std::string> notes;
    z = DirectStart(*disc, &notes, &have_direct);
    if (log)
      for (const auto& note : notes) *log << "guess: " << note << "\n";
    start_notes.insert(start_notes.end(), notes.begin(), notes.end());
    if (have_direct) {
      start_used = "direct";
      Attempt(&z, model_phases);
    } else {
      z = z_first;  // no direct start: the first attempt's last iterate is the result
    }
  }
}

RunResult Run::Impl::Finish(bool timed_out) {
  const bool interrupted = stop && !converged;
  if (timed_out && interrupted) {
    std::ostringstream limit;
    limit << options.time_limit;
    message = "the time limit of " + limit.str() + " s was reached after " + std::to_string(iterations) + " iterations";
  } else if (interrupted) {
    message = "interrupted by a signal (SIGINT or SIGTERM) after " + std::to_string(iterations) + " iterations";
  }
  if (log) {
    *log << (converged ? "converged" : "NOT converged") << (message.empty() ? "" : ": " + message) << "\n";
    log->flush();
  }

  RunResult result;
  Summary& s = result.summary;
  const Problem& problem = disc->GetProblem();
  const EvalStatus solution_status = disc->MakeSolution(z.data(), &result.solution);
  if (!solution_status.ok()) s.controls_error = solution_status.message;
  const EvalStatus objective_status = disc->Objective(z.data(), &s.objective);
  s.objective_ok = objective_status.ok();
  if (!s.objective_ok) s.objective_error = objective_status.message;
  std::vector<double> sensitivity;
  if (converged && disc->Sensitivity(z.data(), &sensitivity).ok())
    for (size_t k = 0; k < sensitivity.size(); ++k) s.sensitivity.push_back({problem.Constants()[k].name, sensitivity[k]});
  // The minimum principle at the final iterate (the backend has already refused a root that fails it).
  s.minimum_principle = disc->CheckMinimumPrinciple(z.data());
  s.has_controls = problem.NumControls() > 0;
  const bool rejected = last.status == SolveStatus::kRootRejected;
  s.status = converged                           ? RunStatus::kConverged
             : timed_out && interrupted          ? RunStatus::kTimeLimitReached
             : interrupted                       ? RunStatus::kInterrupted
             : rejected && !s.minimum_principle.ok ? RunStatus::kMinimumPrincipleViolated
             : rejected                          ? RunStatus::kNotASolution
                                                 : RunStatus::kNotConverged;
  s.message = converged ? std::string("converged") : message;
  s.model = {problem.Name(), model.File(), problem.Hash(), model.Build().plugin_path};
  s.independent = problem.Independent();
  s.free_final = problem.FreeFinal();
  if (s.free_final) s.final_value = z[disc->NodeOffset(disc->NumIntervals()) + problem.NumStates() - 1];
  for (int k = 0; k < problem.NumParams(); ++k) s.parameters.push_back({problem.ParamNames()[k], z[disc->ParamOffset() + k]});
  for (int k = 0; k < problem.NumConstants(); ++k) s.constants.push_back({problem.Constants()[k].name, disc->Constants()[k]});
  s.intervals = disc->NumIntervals();
  s.unknowns = disc->Size();
  s.jacobian_nonzeros = static_cast<int>(disc->JacobianPattern().nnz());
  for (const auto& p : continuation.phases) s.continuation_phase_names.push_back(p.name);
  s.continuation_steps = continuation.steps;
  s.total_iterations = iterations;
  s.start_requested = options.guess ? options.guess_origin : ToString(options.start);
  s.start_used = start_used;
  s.start_notes = start_notes;
  s.last_solve = last;
  s.solver_options = backend->OptionValues();
  s.timings = timings;
  s.timings.setup = setup_seconds;
  s.timings.generate = model.Build().generate_seconds;
  s.timings.compile = model.Build().compile_seconds;
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  s.peak_memory_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
  result.unknowns = z;
  return result;
}

Run::Run(const Model& model, RunOptions options) : impl_(std::make_unique<Impl>(model, std::move(options))) { impl_->Setup(); }
Run::~Run() = default;

const Discretisation& Run::GetDiscretisation() const { return *impl_->disc; }
const Model& Run::GetModel() const { return impl_->model; }

RunResult Run::Solve() {
  Impl& r = *impl_;
  // The continuation writes its step lines to the log and to the progress stream.
  TeeStream both(r.options.log, r.options.progress);
  r.log = r.options.log || r.options.progress ? &both : nullptr;
  for (const std::string& note : r.guess_notes)
    if (r.options.log) *r.options.log << "guess: " << note << "\n";
  r.backend->SetLog(r.options.log, r.options.log_level);
  r.last = SolveResult();
  r.last.backend = r.backend->Name();
  r.converged = false;
  r.message.clear();
  r.iterations = r.attempt_start = 0;
  r.start_notes = r.direct_notes;
  r.timings = Summary::Timings();
  r.stop = false;
  r.disc->SetConstants(r.initial_constants);
  r.disc->SetInterruptFlag(&r.stop);
  const auto solve_start = Clock::now();
  Watchdog watchdog(r.options.interrupt, r.options.time_limit, &r.stop);
  r.z = r.z_start;
  r.Attempt(&r.z, r.phases);
  if (!r.converged && r.options.start == Start::kAuto && r.options.guess && !r.stop) r.FromModelGuess();
  if (!r.converged && r.options.start == Start::kAuto && !r.stop) r.FallBacks();
  watchdog.Disarm();
  r.disc->SetInterruptFlag(nullptr);  // the results evaluate the last iterate
  r.timings.solve = SecondsSince(solve_start);
  RunResult result = r.Finish(watchdog.TimedOut());
  return result;
}

RunResult Solve(const Model& model, const RunOptions& options) { return Run(model, options).Solve(); }

}  // namespace costate
