// A model file built into a loaded plugin: its settings (mesh, continuation, data tables), the
// build (generated and compiled once, cached by content hash) and the Problem it defines.
//
//   costate::Model model = costate::Model::FromFile("examples/dadebo.yaml");
//   std::cout << model.GetProblem().NumStates() << " states, plugin " << model.Build().plugin_path << "\n";
#pragma once

#include <string>

#include "costate/problem.hpp"
#include "costate/symbolic/generator.hpp"

namespace costate {

class Model {
 public:
  // Reads the settings and builds the plugin (symbolic::BuildPlugin). Throws symbolic::ModelError
  // ("FILE:LINE:COLUMN: error: ...") for a bad model file, symbolic::BuildError when the compiler
  // fails and InputError when the file does not exist.
  static Model FromFile(const std::string& path, const symbolic::BuildOptions& options = {});
  // A model file's text (a script's string): written to the cache's texts/ folder under its content
  // hash (File() is that copy, so a run's summary.json can rebuild it) and built as FromFile does.
  // A ModelError names `name` instead of the copy ("<string>:3:7: error: ..."); the default tables
  // of its `data:` section are relative to `data_directory`.
  static Model FromText(const std::string& text, const std::string& name = "<string>",
                        const std::string& data_directory = ".", const symbolic::BuildOptions& options = {});

  const std::string& File() const { return file_; }
  // Where the relative file names of the model's default data tables start: the model file's folder.
  const std::string& DataDirectory() const { return data_directory_; }
  const Problem& GetProblem() const { return problem_; }
  const symbolic::ModelSettings& Settings() const { return settings_; }
  const symbolic::BuildResult& Build() const { return build_; }
  // Seconds of FromFile (reading, and generating and compiling unless the plugin was cached).
  double LoadSeconds() const { return load_seconds_; }

 private:
  Model(std::string file, std::string data_directory, symbolic::ModelSettings settings, symbolic::BuildResult build,
        Problem problem, double seconds);
  static Model Load(const std::string& path, std::string data_directory, const symbolic::BuildOptions& options);
  std::string file_;
  std::string data_directory_;
  symbolic::ModelSettings settings_;
  symbolic::BuildResult build_;
  Problem problem_;
  double load_seconds_ = 0.0;
};

}  // namespace costate
