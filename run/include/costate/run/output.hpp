// The output folder of a run (the files `costate solve` writes) and its way back: a solved folder
// loaded for verification or as a start.
//
//   costate::CheckOutputFolder("out/p", /*force=*/false);   // InputError when it holds results
//   costate::PrepareOutputFolder("out/p");
//   costate::WriteResults(result, "out/p");   // solution.csv, solution_midpoints.csv, summary.json
//   costate::SolvedOutput solved = costate::LoadOutput("out/p");   // model rebuilt (cached), constants, solution
#pragma once

#include <string>
#include <vector>

#include "costate/run/run.hpp"

namespace costate {

// InputError when `folder` holds results of a run (solution.csv, summary.json, ...) and not
// `force`, or when `guess_file` is one of the files the run would write.
void CheckOutputFolder(const std::string& folder, bool force, const std::string& guess_file = "");
// Creates the folder and removes the result files of an earlier run, so that a run killed before
// it writes its own never leaves an old summary.json beside a new solution.csv. Throws OutputError.
void PrepareOutputFolder(const std::string& folder);
// solution.csv, solution_midpoints.csv and summary.json, each written whole and renamed into place.
// Throws OutputError.
void WriteResults(const RunResult& result, const std::string& folder);

// A solution file as a start (RunOptions::guess), with the boundary parameters of the
// summary.json beside it when that was written by the same model (a converged solution then
// restarts converged). Throws InputError.
Solution ReadGuess(const std::string& solution_file, const Problem& problem, std::vector<std::string>* notes);

struct LoadOptions {
  std::string model_file;  // instead of the summary's model.file
  symbolic::BuildOptions build;
  std::vector<DataSource> data;  // the tables, as for RunOptions::data
  std::string interpolation = "linear";
  std::map<std::string, DataTable> tables;  // given directly, as RunOptions::tables
};

// A folder written by a run, loaded back: the model (rebuilt or from the cache), the constants and
// boundary parameters of the summary, the solution of solution.csv and the data tables.
struct SolvedOutput {
  explicit SolvedOutput(Model m) : model(std::move(m)) {}
  Model model;
  std::string summary_path, solution_path;
  std::string summary_hash;  // the model hash the run recorded
  std::string status;        // the run's status ("converged", ...)
  std::vector<double> constants;
  Solution solution;  // with its boundary parameters (rho) from the summary
  std::map<std::string, DataTable> tables;
  std::vector<std::string> notes;  // differences from the run: another hash, defaults used, ...
};
// Throws InputError naming the file (missing, unreadable, an unknown constant) and
// symbolic::ModelError for the model file.
SolvedOutput LoadOutput(const std::string& folder, const LoadOptions& options = {});

// ---- summary.json read back (LoadOutput, ReadGuess) ----

struct Json;  // json_reader.hpp
// The boundary parameters of a summary ("parameters": {name: value}) in the order of `names`;
// empty unless every name has a number (a partial set would mix two solutions).
std::vector<double> ParametersFromSummary(const Json& summary, const std::vector<std::string>& names);
// The model file of a run and its hash (into *summary_hash), from its summary ("model": {"file",
// "hash"}), or `explicit_model` when given. InputError when there is none or it does not exist.
std::string ModelFileFromSummary(const Json& summary, const std::string& summary_path, const std::string& explicit_model,
                                 std::string* summary_hash);

}  // namespace costate
