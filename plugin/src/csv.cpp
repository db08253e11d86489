#include "csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "costate/errors.hpp"

namespace costate {
namespace detail {
namespace {

std::string Trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r' || s[a] == '\n')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r' || s[b - 1] == '\n')) --b;
  std::string out = s.substr(a, b - a);
  if (out.size() >= 2 && out.front() == '"' && out.back() == '"') out = out.substr(1, out.size() - 2);
  return out;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> fields;
  char sep = 0;
  if (line.find(',') != std::string::npos) sep = ',';
  else if (line.find(';') != std::string::npos) sep = ';';
  if (sep != 0) {
    size_t start = 0;
    while (true) {
      const size_t pos = line.find(sep, start);
      fields.push_back(Trim(line.substr(start, pos == std::string::npos ? std::string::npos : pos - start)));
      if (pos == std::string::npos) break;
      start = pos + 1;
    }
    return fields;
  }
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size()) break;
    size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    fields.push_back(Trim(line.substr(i, j - i)));
    i = j;
  }
  return fields;
}

bool ParseDouble(const std::string& s, double* value) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return false;
  // ERANGE on underflow returns a subnormal or zero, which is the number written (solution.csv holds
  // values like 4.9e-324); only an overflow is not a number.
  if (errno == ERANGE && std::isinf(v)) return false;
  *value = v;
  return true;
}

}  // namespace

int CsvFile::Column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

CsvFile ReadCsvFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open '" + path + "': no such file or not readable");
  CsvFile file;
  file.path = path;
  std::string line;
  int line_number = 0;
  size_t width = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    std::vector<std::string> fields = Split(line);
    const std::string where = path + ":" + std::to_string(line_number);
    std::vector<double> values(fields.size());
    bool numeric = true;
    size_t bad = 0;
    for (size_t i = 0; i < fields.size(); ++i) {
      if (!ParseDouble(fields[i], &values[i])) {
        numeric = false;
        bad = i;
        break;
      }
    }
    if (first) {
      first = false;
      width = fields.size();
      if (!numeric) {
        file.header = fields;
        continue;
      }
    }
    if (fields.size() != width)
      throw InputError(where + ": expected " + std::to_string(width) + " fields, found " + std::to_string(fields.size()));
    if (!numeric)
      throw InputError(where + ": cannot parse '" + fields[bad] + "' as a number (column " + std::to_string(bad + 1) + ")");
    for (size_t i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values[i]))
        throw InputError(where + ": non-finite value '" + fields[i] + "' (column " + std::to_string(i + 1) + ")");
    }
    file.rows.push_back(std::move(values));
    file.line_numbers.push_back(line_number);
  }
  return file;
}

std::string FormatDouble(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

}  // namespace detail
}  // namespace costate
