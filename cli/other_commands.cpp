// `costate gen`, `costate build` and `costate plot`.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "costate/symbolic/generator.hpp"

namespace costate::cli {

namespace fs = std::filesystem;

int Gen(const std::vector<std::string>& args) {
  std::string model, out;
  for (size_t i = 0; i < args.size(); ++i) {
    if ((args[i] == "-o" || args[i] == "--output") && i + 1 < args.size()) out = args[++i];
    else if (!args[i].empty() && args[i][0] == '-') { std::cerr << "costate gen: unknown option '" << args[i] << "'\n"; return kExitBadInput; }
    else model = args[i];
  }
  if (model.empty() || out.empty()) {
    std::cerr << "costate gen: usage: costate gen MODEL.yaml -o DIR\n";
    return kExitBadInput;
  }
  try {
    symbolic::GeneratedSources s = symbolic::Generate(model, out);
    std::cout << "model " << s.model_name << " (hash " << s.hash << "): " << s.files.size() << " files in " << out
              << " (derivation " << s.derive_seconds << " s, emission " << s.emit_seconds << " s); build with: make -C "
              << out << " -j\n";
  } catch (const symbolic::ModelError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitConverged;
}

int Build(const std::vector<std::string>& args) {
  symbolic::BuildOptions options;
  std::string model;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--force") options.force = true;
    else if (args[i] == "--verbose") options.verbose = true;
    else if (args[i] == "--cache" && i + 1 < args.size()) options.cache_dir = args[++i];
    else if (!args[i].empty() && args[i][0] == '-') { std::cerr << "costate build: unknown option '" << args[i] << "'\n"; return kExitBadInput; }
    else model = args[i];
  }
  if (model.empty()) {
    std::cerr << "costate build: usage: costate build MODEL.yaml [--force] [--cache DIR]\n";
    return kExitBadInput;
  }
  try {
    symbolic::BuildResult r = symbolic::BuildPlugin(model, options);
    if (!r.cache_note.empty()) std::cerr << "costate build: " << r.cache_note << "\n";
    std::cout << r.plugin_path << "\n";
    if (!r.from_cache)
      std::cerr << "generated in " << r.generate_seconds << " s, compiled in " << r.compile_seconds << " s\n";
  } catch (const symbolic::ModelError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitConverged;
}

namespace {

std::vector<std::string> CsvHeader(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cols;
  std::stringstream s(line);
  std::string c;
  while (std::getline(s, c, ',')) cols.push_back(c);
  return cols;
}

// One PNG with a panel per column (gnuplot, pngcairo).
void PlotColumns(std::ostream& script, const fs::path& csv, const std::vector<int>& columns,
                 const std::vector<std::string>& names, const std::string& xlabel, const fs::path& png) {
  if (columns.empty()) return;
  const int cols = columns.size() > 1 ? 2 : 1;
  const int rows = static_cast<int>((columns.size() + cols - 1) / cols);
  script << "set terminal pngcairo size " << 640 * cols << "," << 300 * rows << " font ',10'\n"
         << "set output '" << png.string() << "'\n"
         << "set multiplot layout " << rows << "," << cols << "\n";
  for (int c : columns)
    script << "set xlabel '" << xlabel << "'\nset title '" << names[c] << "'\nplot '" << csv.string()
           << "' using 1:" << c + 1 << " with lines lw 2 notitle\n";
  script << "unset multiplot\nset output\n";
}

}  // namespace

int Plot(const std::vector<std::string>& args) {
  if (args.size() != 1) {
    std::cerr << "costate plot: usage: costate plot OUTDIR (a directory written by costate solve)\n";
    return kExitBadInput;
  }
  const fs::path dir = args[0];
  const fs::path csv = dir / "solution.csv";
  if (!fs::exists(csv)) {
    std::cerr << "costate plot: " << csv.string() << " does not exist (run costate solve -o " << dir.string() << " first)\n";
    return kExitBadInput;
  }
  std::vector<std::string> names = CsvHeader(csv);
  if (names.size() < 2) {
    std::cerr << "costate plot: " << csv.string() << " has no data columns\n";
    return kExitBadInput;
  }
  // Columns: independent variable, states, lambda_<state>, controls.
  std::vector<int> states, costates, controls;
  int n = 0;
  for (size_t c = 1; c < names.size(); ++c)
    if (names[c].rfind("lambda_", 0) == 0) ++n;
  for (size_t c = 1; c < names.size(); ++c) {
    int k = static_cast<int>(c);
    if (k <= n) states.push_back(k);
    else if (k <= 2 * n) costates.push_back(k);
    else controls.push_back(k);
  }
  std::ostringstream script;
  script << "set datafile separator ','\nset grid\n";
  PlotColumns(script, csv, states, names, names[0], dir / "states.png");
  PlotColumns(script, csv, costates, names, names[0], dir / "costates.png");
  PlotColumns(script, csv, controls, names, names[0], dir / "controls.png");
  const fs::path script_file = dir / "plot.gnuplot";
  std::ofstream(script_file) << script.str();
  int rc = std::system(("gnuplot '" + script_file.string() + "' 2> '" + (dir / "plot.log").string() + "'").c_str());
  if (rc != 0) {
    std::cerr << "costate plot: gnuplot failed (is gnuplot installed? see " << (dir / "plot.log").string() << ")\n";
    return kExitBadInput;
  }
  std::cout << "plots: " << (dir / "states.png").string() << ", " << (dir / "costates.png").string()
            << (controls.empty() ? "" : ", " + (dir / "controls.png").string()) << "\n";
  return kExitConverged;
}

}  // namespace costate::cli
