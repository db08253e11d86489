#include "costate/run/model.hpp"

#include <chrono>
#include <filesystem>

#include "costate/errors.hpp"
#include "costate/output_file.hpp"

namespace costate {

namespace fs = std::filesystem;

Model::Model(std::string file, std::string data_directory, symbolic::ModelSettings settings,
             symbolic::BuildResult build, Problem problem, double seconds)
    : file_(std::move(file)), data_directory_(std::move(data_directory)), settings_(std::move(settings)),
      build_(std::move(build)), problem_(std::move(problem)), load_seconds_(seconds) {}

Model Model::Load(const std::string& path, std::string data_directory, const symbolic::BuildOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  symbolic::ModelSettings settings = symbolic::ReadSettings(path);
  symbolic::BuildResult build = symbolic::BuildPlugin(path, options);
  Problem problem = Problem::Load(build.plugin_path, build.hash);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Model(path, std::move(data_directory), std::move(settings), std::move(build), std::move(problem), seconds);
}

Model Model::FromFile(const std::string& path, const symbolic::BuildOptions& options) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path + ": error: no such model file");
  return Load(path, fs::path(path).parent_path().string(), options);
}

Model Model::FromText(const std::string& text, const std::string& name, const std::string& data_directory,
                      const symbolic::BuildOptions& options) {
  // The text's own hash names the copy, so the same text reuses one file (and its cached plugin).
  const fs::path copy = fs::path(symbolic::CacheDirectory(options)) / "texts" / (symbolic::HashHex(text) + ".yaml");
  std::error_code ec;
  fs::create_directories(copy.parent_path(), ec);
  WriteFileAtomically(copy.string(), text);
  try {
    return Load(copy.string(), data_directory, options);
  } catch (const symbolic::ModelError& e) {
    if (e.file() != copy.string()) throw;
    throw symbolic::ModelError(name, e.line(), e.column(), e.message());
  }
}

}  // namespace costate
