// `--data` of solve, verify and direct: NAME=FILE, or a folder holding NAME.csv for the model's data
// functions (what `costate track export` writes), and the tables they load.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "costate/data_table.hpp"
#include "costate/symbolic/generator.hpp"

namespace costate::cli {

struct DataArgument {
  std::string name;  // empty: `file` is a folder
  std::string file;
};

// NAME=FILE, or an existing folder. Throws InputError "--data expects NAME=FILE or a folder, got '...'".
DataArgument ParseDataArgument(const std::string& text);

// The model file's default tables (relative to it), then the arguments in order (a later one wins):
// a folder gives every data function of the model (`names`) whose NAME.csv it holds, and must hold
// at least one. Every data function needs a table and every file must exist (InputError naming the
// data function and the file).
std::map<std::string, DataTable> LoadDataTables(const std::vector<std::string>& names,
                                                const std::vector<symbolic::DataSetting>& declared,
                                                const std::string& model_file,
                                                const std::vector<DataArgument>& arguments,
                                                const std::string& interpolation);

}  // namespace costate::cli
