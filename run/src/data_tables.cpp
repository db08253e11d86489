// RunOptions::data: the tables of a model's data functions (run.hpp, LoadDataTables).
#include <algorithm>
#include <filesystem>

#include "costate/did_you_mean.hpp"
#include "costate/errors.hpp"
#include "costate/run/run.hpp"

namespace costate {

namespace fs = std::filesystem;

std::map<std::string, DataTable> LoadDataTables(const Model& model, const std::vector<DataSource>& sources,
                                                const std::string& interpolation,
                                                const std::map<std::string, DataTable>& given) {
  const std::vector<std::string> names = model.GetProblem().DataNames();
  for (const auto& entry : given)
    if (std::find(names.begin(), names.end(), entry.first) == names.end())
      throw InputError("a table for '" + entry.first + "', which is not a data function of " + model.File() +
                       Suggestion(entry.first, names));
  std::map<std::string, std::pair<std::string, std::string>> files;  // name -> (file, interpolation)
  for (const auto& d : model.Settings().data)
    if (!d.file.empty())
      files[d.name] = {(fs::path(model.DataDirectory()) / d.file).string(),
                       d.interpolation.empty() ? "linear" : d.interpolation};
  for (const DataSource& source : sources) {
    if (!source.name.empty()) {
      files[source.name] = {source.file, interpolation};
      continue;
    }
    std::string wanted;
    int found = 0;
    for (const std::string& name : names) {
      const fs::path file = fs::path(source.file) / (name + ".csv");
      wanted += (wanted.empty() ? "" : ", ") + name + ".csv";
      if (fs::exists(file)) {
        files[name] = {file.string(), interpolation};
        ++found;
      }
    }
    if (found == 0)
      throw InputError("--data " + source.file + ": the folder holds none of the model's data tables (" +
                       (wanted.empty() ? std::string("the model declares no data functions") : wanted) + ")");
  }
  for (const auto& entry : given) files.erase(entry.first);
  for (const std::string& name : names)
    if (!files.count(name) && !given.count(name))
      throw InputError("no table for data function '" + name + "' of " + model.File() + " (--data " + name +
                       "=FILE, or --data DIR with " + name + ".csv in DIR)");
  std::map<std::string, DataTable> tables;
  for (const auto& [name, spec] : files) {
    if (!fs::exists(spec.first))
      throw InputError("data file " + spec.first + " for data function '" + name + "' does not exist");
    DataTableOptions options;
    options.interpolation = InterpolationFromString(spec.second);
    tables.emplace(name, DataTable::FromCsv(spec.first, options));
  }
  for (const auto& [name, table] : given) tables.insert_or_assign(name, table);
  return tables;
}

}  // namespace costate
