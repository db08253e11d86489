// Internal: reading small numeric CSV files (data tables, solutions). Not installed.
#pragma once

#include <string>
#include <vector>

namespace costate {
namespace detail {

struct CsvFile {
  std::string path;
  std::vector<std::string> header;           // empty when the file has no header line
  std::vector<std::vector<double>> rows;     // every row has the same number of fields
  std::vector<int> line_numbers;             // 1-based line of each row, for messages
  // Index of a header column, -1 when absent.
  int Column(const std::string& name) const;
};

// Fields are separated by commas (or, in a line without commas, by semicolons, tabs or blanks).
// Blank lines and lines starting with '#' are skipped. The first remaining line is a header when
// any of its fields is not a number. Throws InputError naming file:line.
CsvFile ReadCsvFile(const std::string& path);

// "%.17g": enough digits to read back the same double.
std::string FormatDouble(double v);

}  // namespace detail
}  // namespace costate
