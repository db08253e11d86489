// The output folder of a run and its way back (output.hpp).
#include "costate/run/output.hpp"

#include <filesystem>

#include "costate/did_you_mean.hpp"
#include "costate/errors.hpp"
#include "costate/output_file.hpp"
#include "costate/run/json_reader.hpp"

namespace costate {

namespace fs = std::filesystem;

namespace {

constexpr const char* kResultFiles[] = {"solution.csv", "summary.json", "solution_midpoints.csv", "iterations.log"};

bool SamePath(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::exists(a) && fs::exists(b) && fs::equivalent(a, b, ec);
}

}  // namespace

void CheckOutputFolder(const std::string& folder, bool force, const std::string& guess_file) {
  const fs::path dir(folder);
  bool holds = false;
  for (const char* f : kResultFiles) holds = holds || fs::exists(dir / f);
  if (holds && !force)
    throw InputError(folder + " already holds results; choose another -o OUTDIR or pass --force to overwrite");
  if (!guess_file.empty() && SamePath(guess_file, dir / "solution.csv"))
    throw InputError("the guess " + guess_file + " would be overwritten by the results; copy it or choose another -o OUTDIR");
}

void PrepareOutputFolder(const std::string& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw OutputError("cannot create " + folder + ": " + ec.message());
  for (const char* f : {"summary.json", "solution.csv", "solution_midpoints.csv"}) fs::remove(fs::path(folder) / f, ec);
}

void WriteResults(const RunResult& result, const std::string& folder) {
  const fs::path dir(folder);
  result.solution.WriteCsv((dir / "solution.csv").string(), (dir / "solution_midpoints.csv").string());
  WriteFileAtomically((dir / "summary.json").string(), result.summary.ToJson());
}

Solution ReadGuess(const std::string& solution_file, const Problem& problem, std::vector<std::string>* notes) {
  if (!fs::exists(solution_file)) throw InputError("guess file " + solution_file + " does not exist");
  Solution previous = Solution::ReadCsv(solution_file, problem, notes);
  // The boundary parameters are not columns of the CSV: take them from the summary.json written
  // beside it by the same model.
  const fs::path summary_path = fs::path(solution_file).parent_path() / "summary.json";
  if (problem.NumParams() > 0 && fs::exists(summary_path)) {
    const Json summary = ReadJsonFile(summary_path);
    const Json* model = summary.Find("model");
    const Json* name = model ? model->Find("name") : nullptr;
    if (name && name->type == Json::Type::kString && name->string == problem.Name()) {
      previous.rho = ParametersFromSummary(summary, problem.ParamNames());
      if (!previous.rho.empty() && notes) notes->push_back("boundary parameters from " + summary_path.string());
    }
  }
  return previous;
}

SolvedOutput LoadOutput(const std::string& folder, const LoadOptions& options) {
  const fs::path dir(folder);
  const fs::path summary_path = dir / "summary.json", solution_path = dir / "solution.csv";
  for (const fs::path& p : {summary_path, solution_path})
    if (!fs::exists(p)) throw InputError(p.string() + " does not exist (run costate solve -o " + folder + " first)");
  const Json summary = ReadJsonFile(summary_path);
  if (summary.type != Json::Type::kObject) throw InputError(summary_path.string() + ": not a JSON object");
  std::string summary_hash;
  const std::string model_file = ModelFileFromSummary(summary, summary_path.string(), options.model_file, &summary_hash);
  SolvedOutput out(Model::FromFile(model_file, options.build));
  out.summary_path = summary_path.string();
  out.solution_path = solution_path.string();
  out.summary_hash = summary_hash;
  const Problem& problem = out.model.GetProblem();
  const symbolic::BuildResult& build = out.model.Build();
  if (!build.cache_note.empty()) out.notes.push_back(build.cache_note);
  if (!summary_hash.empty() && summary_hash != build.hash)
    out.notes.push_back("the model hash " + build.hash + " differs from the solve's " + summary_hash +
                        " (model file or generator changed since the solve)");
  if (const Json* status = summary.Find("status"); status && status->type == Json::Type::kString) {
    out.status = status->string;
    if (out.status != "converged")
      out.notes.push_back("the solve did not converge (status '" + out.status + "'): its last iterate is checked");
  }

  // Constants by name: the solve's values; a name the model does not know is an error.
  out.constants = problem.DefaultConstants();
  if (const Json* c = summary.Find("constants"); c && c->type == Json::Type::kObject) {
    std::vector<char> seen(out.constants.size(), 0);
    for (const auto& [name, value] : c->object) {
      const int k = problem.FindConstant(name);
      if (k < 0)
        throw InputError(summary_path.string() + ": unknown constant '" + name + "' of model '" + problem.Name() + "'" +
                         Suggestion(name, problem.ConstantNames()));
      if (value.type != Json::Type::kNumber) throw InputError(summary_path.string() + ": constant '" + name + "' is not a number");
      out.constants[k] = value.number;
      seen[k] = 1;
    }
    for (size_t k = 0; k < seen.size(); ++k)
      if (!seen[k]) out.notes.push_back("constant '" + problem.Constants()[k].name + "' not in the summary: its default");
  } else {
    out.notes.push_back("no constants in the summary: the model's defaults");
  }

  out.tables = LoadDataTables(out.model, options.data, options.interpolation, options.tables);
  out.solution = Solution::ReadCsv(solution_path.string(), problem, &out.notes);
  if (auto rho = ParametersFromSummary(summary, problem.ParamNames()); !rho.empty()) out.solution.rho = rho;
  return out;
}

std::vector<double> ParametersFromSummary(const Json& summary, const std::vector<std::string>& names) {
  const Json* params = summary.Find("parameters");
  if (!params || params->type != Json::Type::kObject) return {};
  std::vector<double> rho(names.size());
  for (size_t k = 0; k < names.size(); ++k) {
    const Json* value = params->Find(names[k]);
    if (!value || value->type != Json::Type::kNumber) return {};
    rho[k] = value->number;
  }
  return rho;
}

std::string ModelFileFromSummary(const Json& summary, const std::string& summary_path, const std::string& explicit_model,
                                 std::string* summary_hash) {
  const Json* model = summary.Find("model");
  if (const Json* hash = model ? model->Find("hash") : nullptr; hash && hash->type == Json::Type::kString)
    *summary_hash = hash->string;
  std::string model_file = explicit_model;
  if (model_file.empty()) {
    const Json* file = model ? model->Find("file") : nullptr;
    if (!file || file->type != Json::Type::kString)
      throw InputError(summary_path + ": no model.file (give the model with --model FILE)");
    model_file = file->string;
  }
  std::error_code ec;  // a name the system refuses (too long, ...) is reported like a missing file
  if (!fs::exists(model_file, ec))
    throw InputError("model file " + model_file + " (from " + (explicit_model.empty() ? summary_path : "--model") +
                     ") does not exist" + (ec ? " (" + ec.message() + ")" : std::string()) +
                     "; run from the directory of the solve or give --model FILE");
  return model_file;
}

}  // namespace costate
