// The run API: a model file solved end to end (constants, data tables, mesh, start, backend with
// its options, continuation) into a Solution and a Summary. `costate solve` is argument parsing
// over this; a C++ program links costate::costate and does the same (examples/cpp/).
//
//   costate::Model model = costate::Model::FromFile("examples/pendulum_theta.yaml");  // cached plugin
//   costate::RunOptions options;
//   options.intervals = 400;                          // 0: the model file's mesh
//   options.constants = {{"tau_epsilon", 1e-4}};      // like --set
//   options.solver = "kinsol";                        // any name of costate solvers
//   options.solver_options = {{"max_iterations", "50"}};   // or options.backend, typed
//   options.progress = &std::cout;                    // a line per continuation step and start
//   costate::RunResult result = costate::Solve(model, options);
//   if (result.summary.Converged())
//     std::cout << result.summary.objective.total << " " << result.solution.Costate(0, 0) << "\n";
//   costate::WriteResults(result, "out/pendulum");    // output.hpp: the files of costate solve
//
// Run never throws for a solver outcome (the Summary's status says what happened, the Solution
// holds the last iterate). Bad input (an unknown constant or solver option, a missing data table,
// a mesh too large for the memory, a singular mass matrix at the start) throws InputError.
#pragma once

#include <atomic>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "costate/data_table.hpp"
#include "costate/continuation/continuation.hpp"
#include "costate/run/model.hpp"
#include "costate/run/summary.hpp"
#include "costate/solution.hpp"

namespace costate {

// Data tables for the model's data functions, read from files: NAME=FILE, or a folder holding
// NAME.csv for each data function it has (what `costate track export` writes).
struct DataSource {
  std::string name;  // empty: `file` is a folder
  std::string file;
};

// The model file's default tables (relative to Model::DataDirectory()), then `sources` in order,
// then the tables `given` directly (a later one wins): every data function needs a table, every
// file must exist and every given table must be a data function's (InputError naming both).
std::map<std::string, DataTable> LoadDataTables(const Model& model, const std::vector<DataSource>& sources,
                                                const std::string& interpolation = "linear",
                                                const std::map<std::string, DataTable>& given = {});

// Where the first solve starts (method.md section 3, "Starts").
enum class Start {
  kAuto,    // the model's guess; when that fails, the fall-backs (least-squares costates, the other
            // Newton globalisations, regularised controls, the direct transcription). With a
            // RunOptions::guess: that guess first, then the model's guess and its fall-backs
  kGuess,   // the model's guess only
  kDirect,  // Ipopt's direct transcription on a coarser mesh
};
const char* ToString(Start start);  // "auto", "guess", "direct"

struct RunOptions {
  int intervals = 0;  // 0: the model file's mesh (with its segments)
  std::vector<std::pair<std::string, double>> constants;  // set in order (an unknown name: InputError)
  std::vector<DataSource> data;                            // after the model file's own tables
  std::map<std::string, DataTable> tables;                 // given directly; win over files
  std::string interpolation = "linear";                    // of the tables read from `data`

  Start start = Start::kAuto;
  // A previous solution of the same model (any mesh: interpolated), the start instead of the
  // model's guess; its boundary parameters are used when it has them (Solution::rho).
  std::optional<Solution> guess;
  std::string guess_origin = "file";  // what `guess` is, for the summary's start (requested and used)
  // The constants `guess` was solved at (by name). With `continuation` nullopt the run then
  // continues from them to its own (ContinuationFromGuess) instead of the model file's phases.
  std::optional<std::vector<std::pair<std::string, double>>> guess_constants;

  std::string solver = "newton";  // a name of ListBackends() (adapters/registry)
  std::vector<std::pair<std::string, std::string>> solver_options;  // SetOption in order
  // Or a backend configured through its typed options (e.g. NewtonBackend::options()), used
  // instead of `solver` and `solver_options`; the caller keeps it (its last report, its options).
  std::shared_ptr<SolverBackend> backend;

  // The continuation phases: nullopt takes the model file's, an empty list solves at once.
  std::optional<std::vector<ContinuationPhase>> continuation;
  ContinuationOptions continuation_options;  // its step control (print_level and log are set by Run)

  double time_limit = 0.0;  // seconds of solving (after setup); 0: none
  const std::atomic<bool>* interrupt = nullptr;  // set it (e.g. from a signal handler) to stop

  std::ostream* log = nullptr;       // every iteration, continuation step and start note
  int log_level = 1;                 // 2: the backend's trace (rejected trial steps)
  std::ostream* progress = nullptr;  // one line per continuation step and per start tried
};

struct RunResult {
  Summary summary;
  Solution solution;             // the last iterate (controls NaN where they could not be solved)
  std::vector<double> unknowns;  // Z of the last iterate (Discretisation layout)
};

// One run, in two steps: the constructor builds the mesh, the data tables, the discretisation,
// the backend and the start, and throws InputError for bad input (nothing is solved yet, so a
// caller can refuse before it creates any file); Solve() then solves, as often as it is called
// (each time from the start the constructor built).
class Run {
 public:
  Run(const Model& model, RunOptions options);
  ~Run();
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  RunResult Solve();

  const Discretisation& GetDiscretisation() const;
  const Model& GetModel() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Run(model, options).Solve().
RunResult Solve(const Model& model, const RunOptions& options);

// The backend `solver` with `options` set in order; InputError for an unknown or unavailable
// solver (naming `costate solvers`) or an option it refuses.
std::unique_ptr<SolverBackend> MakeConfiguredBackend(const std::string& solver,
                                                     const std::vector<std::pair<std::string, std::string>>& options);

// The continuation phases a model file declares (its `continuation:` section).
std::vector<ContinuationPhase> ModelContinuation(const Model& model);

// The continuation of a warm start: from a solution at the constants `from` to a run at `to` (both
// by name), one phase "from the guess's constants" blending each constant that differs (linearly;
// geometrically when positive and changed by more than a factor 10), its first step the whole way
// (halved by the step control when that fails, down to 1/16: a warm start that needs smaller steps
// costs more than the model's own start, which Start::kAuto then takes). Empty when no constant
// differs: the guess is then solved at once.
std::vector<ContinuationPhase> ContinuationFromGuess(const std::vector<std::pair<std::string, double>>& from,
                                                     const std::vector<std::pair<std::string, double>>& to);

}  // namespace costate
