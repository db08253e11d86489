// Solves a model file with the run API (costate/run/run.hpp) and prints the objective and the
// first costate at the initial node:  solve_model MODEL.yaml [INTERVALS]
#include <cstdlib>
#include <exception>
#include <iomanip>
#include <iostream>

#include "costate/run/run.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: solve_model MODEL.yaml [INTERVALS]\n";
    return 2;
  }
  try {
    const costate::Model model = costate::Model::FromFile(argv[1]);  // generated, compiled, cached
    costate::RunOptions options;
    if (argc > 2) options.intervals = std::atoi(argv[2]);
    options.progress = &std::cerr;  // a line per continuation step
    const costate::RunResult result = costate::Solve(model, options);
    const costate::Summary& summary = result.summary;
    std::cout << std::setprecision(17) << "status " << costate::ToString(summary.status) << "\n"
              << "objective " << summary.objective.total << "\n"
              << "iterations " << summary.total_iterations << "\n"
              << model.GetProblem().CostateNames()[0] << "(0) " << result.solution.Costate(0, 0) << "\n";
    return summary.Converged() ? 0 : 1;
  } catch (const std::exception& e) {  // a model-file error names file, line and column
    std::cerr << e.what() << "\n";
    return 2;
  }
}
