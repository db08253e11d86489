#include "data_arguments.hpp"

#include <filesystem>

#include "arguments.hpp"
#include "costate/errors.hpp"

namespace costate::cli {

namespace fs = std::filesystem;

DataArgument ParseDataArgument(const std::string& text) {
  std::error_code error;
  if (!text.empty() && fs::is_directory(text, error)) return {"", text};
  const auto split = SplitNameValue(text);
  if (!split) throw InputError("--data expects NAME=FILE or a folder, got '" + text + "'");
  return {split->first, split->second};
}

std::map<std::string, DataTable> LoadDataTables(const std::vector<std::string>& names,
                                                const std::vector<symbolic::DataSetting>& declared,
                                                const std::string& model_file,
                                                const std::vector<DataArgument>& arguments,
                                                const std::string& interpolation) {
  std::map<std::string, std::pair<std::string, std::string>> files;  // name -> (file, interpolation)
  for (const auto& d : declared)
    if (!d.file.empty())
      files[d.name] = {(fs::path(model_file).parent_path() / d.file).string(),
                       d.interpolation.empty() ? "linear" : d.interpolation};
  for (const DataArgument& argument : arguments) {
    if (!argument.name.empty()) {
      files[argument.name] = {argument.file, interpolation};
      continue;
    }
    std::string wanted;
    int found = 0;
    for (const std::string& name : names) {
      const fs::path file = fs::path(argument.file) / (name + ".csv");
      wanted += (wanted.empty() ? "" : ", ") + name + ".csv";
      if (fs::exists(file)) {
        files[name] = {file.string(), interpolation};
        ++found;
      }
    }
    if (found == 0)
      throw InputError("--data " + argument.file + ": the folder holds none of the model's data tables (" +
                       (wanted.empty() ? std::string("the model declares no data functions") : wanted) + ")");
  }
  for (const std::string& name : names)
    if (!files.count(name))
      throw InputError("no table for data function '" + name + "' of " + model_file + " (--data " + name +
                       "=FILE, or --data DIR with " + name + ".csv in DIR)");
  std::map<std::string, DataTable> tables;
  for (const auto& [name, spec] : files) {
    if (!fs::exists(spec.first))
      throw InputError("data file " + spec.first + " for data function '" + name + "' does not exist");
    DataTableOptions options;
    options.interpolation = InterpolationFromString(spec.second);
    tables.emplace(name, DataTable::FromCsv(spec.first, options));
  }
  return tables;
}

}  // namespace costate::cli
