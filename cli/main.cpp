// The `costate` command: gen, build, solve, solvers, plot. Exit codes: 0 converged (or done), 1 not
// converged (files still written), 2 bad input.
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "costate/symbolic/generator.hpp"

namespace {

const char* const kUsage = R"(costate: optimal control by the indirect method.

usage:
  costate gen MODEL.yaml -o DIR          write the generated C++ of a model (and a Makefile) to DIR
  costate build MODEL.yaml [--force]     generate and compile the plugin into the cache, print its path
  costate solve MODEL.yaml [options]     solve the optimal control problem
  costate solvers [NAME]                 list the solver backends and whether each is built in; the options of one
  costate plot OUTDIR                    draw PNG plots of OUTDIR/solution.csv
  costate track show|export|info FILE    draw a track (PNG), write its kappa/wL/wR tables (costate track --help)
  costate verify --shooting OUTDIR       check a solve by IDAS shooting from its nodes (verify options)
  costate verify --direct OUTDIR         check a solve against Ipopt's direct transcription on its mesh
  costate --help | --version

solve options:
  --mesh N                 uniform mesh of N intervals (default: the model file's mesh)
  --set NAME=VALUE         override a constant (also penalty epsilon/tolerance and switches); repeatable
  --data NAME=FILE         table of a data function (CSV z,value); repeatable
  --data DIR               every data function of the model whose NAME.csv is in DIR (the folder
                           costate track export writes); a later --data wins
  --interpolation KIND     linear (default) or spline, for --data tables
  --guess FILE             start from an earlier solution.csv (any mesh); under --start auto a solve
                           from it that fails goes on from the model's guess as below
  --start auto|guess|direct
                           where the solve starts: auto (default) from the model's guess and, when that
                           solve fails, again from it with least-squares costates, other Newton
                           globalisations, regularised controls, then from the direct transcription;
                           guess: the model's guess only; direct: Ipopt's direct transcription on
                           every 4th node (states, multipliers). The start used is in summary.json (start)
  --guess direct           the same as --start direct
  --solver NAME            the backend: newton (default), kinsol, ceres, ipopt (see costate solvers)
  --solver-option NAME=VALUE
                           an option of the backend, e.g. globalisation=none for kinsol; repeatable
                           (costate solvers NAME lists them; an unknown name is an error)
  --tol T                  newton: tolerance on the scaled correction (default 1e-10)
  --max-iterations K       iteration limit per solve of any backend (default 200)
  --time-limit S           stop the solve after S seconds of wall time (after generation and
                           compilation): status "time limit reached", the last iterate written, exit 1
  --continuation NAME=A:B  replace the model's continuation by one phase blending NAME from A to B;
                           repeatable (all in one phase)
  --no-continuation        solve once at the constants' values, ignoring the model's continuation
  --continuation-option NAME=VALUE
                           the step control: initial_step (0.2), min_step (1e-3), max_step (1),
                           growth_factor (1.5), reduction_factor (0.5), quick_iterations (5: a step
                           solved in at most this many iterations grows), slow_iterations (0: never;
                           N: one solved in more than N shrinks, while shrinking makes the solves
                           quicker), max_solves (1000),
                           path_tolerance (1e-4: newton's tolerance for every problem but the final
                           one, which is solved to --tol; 0: all to --tol); repeatable
  --verify KIND            after a converged solve, run costate verify --KIND OUTDIR (shooting or direct;
                           repeatable); a failed verification makes the exit code 1
  --restricted             newton: the restricted acceptance test theta <= 1 - lambda/4
  -o, --output OUTDIR      where to write results (default: out/<model name>)
  --force                  overwrite an OUTDIR that already holds results
  --quiet                  do not print the iteration table
  --progress               print one line per continuation step and start instead of the iteration table
                           (iterations.log still has the table)
  --trace                  newton: also log every trial step (damping, contraction; for a rejected one the
                           unknown where the step is least linear, e.g. a barrier saturating at one node)
  --cache DIR              plugin cache directory (default: $COSTATE_CACHE_DIR or ~/.cache/costate)

verify options (costate verify --shooting OUTDIR; reads OUTDIR/summary.json and solution.csv):
  --window M               intervals per shooting window (default 4)
  --rtol R, --atol A       IDAS tolerances (default 1e-10, 1e-12)
  --threshold T            pass when the max scaled defect is below T (default 1e-4)
  --max-steps K            IDAS steps per window (default 50000)
  --frozen-controls        integrate with the solution's controls held on each interval, not u(y) from
                           g = 0 (the state and costate equations under the computed controls; for models
                           whose eliminated controls make the Hamiltonian flow explode within a window)
  --model FILE             the model file, when summary.json's path does not resolve from here
  --data NAME=FILE|DIR     tables of data functions, as for solve; --interpolation, --cache, --quiet too
  writes OUTDIR/verify_shooting.json; exit 0 passed, 1 defect above T or a window failed, 2 bad input

verify --direct options (the same midpoint rule, controls as NLP variables, Ipopt with MUMPS):
  --start solution|guess   Ipopt from the solve's states and controls (default) or the model's guess
  --tol T                  Ipopt tol (default 1e-10); --max-iterations K (default 3000)
  --hessian exact|limited-memory    --linear-solver mumps (the only one this Ipopt has)
  --threshold T            pass when |J_direct - J_indirect| / |J_indirect| <= T (default 1e-6)
  --costate-threshold C    and the costates from the multipliers are within C of the solve's,
                           relative to each costate's largest value (default 1e-3)
  --model, --data, --interpolation, --cache, --quiet as for --shooting
  writes OUTDIR/verify_direct.json and OUTDIR/direct_solution.csv; exit 0 passed, 1 failed, 2 bad input

files written by solve:
  OUTDIR/solution.csv            independent variable, states, costates lambda_<state>, controls (at nodes)
  OUTDIR/solution_midpoints.csv  controls at the mesh midpoints, where they are computed
  OUTDIR/summary.json            status, message, objective and its parts, parameters, sensitivities,
                                 iterations per continuation step, residual, timings, peak memory,
                                 solver options, the start used, the minimum principle (smallest
                                 eigenvalue of d2H/du2)
  OUTDIR/iterations.log          the iteration tables of the backend

exit codes:
  0  converged (the necessary conditions hold, the minimum principle on every interval included)
  1  not converged, or a root where the controls do not minimise H (status "minimum principle
     violated", naming the intervals and the control), "interrupted" by SIGINT/SIGTERM or
     "time limit reached" (the solve stops at its next evaluation); the last iterate is written
  2  bad input, or a result file that cannot be written (each is written whole, then renamed)
)";

}  // namespace

namespace costate::cli {
int Solvers(const std::vector<std::string>& args);  // solve_command.cpp
}  // namespace costate::cli

int main(int argc, char** argv) {
  costate::symbolic::ReexecForReproducibleGeneration(argv);  // generated bytes independent of ASLR
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << kUsage;
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    std::cout << "costate " << COSTATE_VERSION << "\n";
    return 0;
  }
  const std::string command = args[0];
  args.erase(args.begin());
  try {
    if (command == "gen") return costate::cli::Gen(args);
    if (command == "build") return costate::cli::Build(args);
    if (command == "solve") return costate::cli::Solve(args);
    if (command == "solvers") return costate::cli::Solvers(args);
    if (command == "plot") return costate::cli::Plot(args);
    if (command == "track") return costate::cli::Track(args);
    if (command == "verify") return costate::cli::Verify(args);
  } catch (const std::exception& e) {
    std::cerr << "costate " << command << ": " << e.what() << "\n";
    return 2;
  }
  std::cerr << "costate: unknown command '" << command << "' (gen, build, solve, solvers, plot; see costate --help)\n";
  return 2;
}
