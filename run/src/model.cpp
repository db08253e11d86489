#include "costate/run/model.hpp"

#include <chrono>
#include <filesystem>

#include "costate/errors.hpp"

namespace costate {

Model::Model(std::string file, symbolic::ModelSettings settings, symbolic::BuildResult build, Problem problem, double seconds)
    : file_(std::move(file)), settings_(std::move(settings)), build_(std::move(build)), problem_(std::move(problem)),
      load_seconds_(seconds) {}

Model Model::FromFile(const std::string& path, const symbolic::BuildOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": error: no such model file");
  symbolic::ModelSettings settings = symbolic::ReadSettings(path);
  symbolic::BuildResult build = symbolic::BuildPlugin(path, options);
  Problem problem = Problem::Load(build.plugin_path, build.hash);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Model(path, std::move(settings), std::move(build), std::move(problem), seconds);
}

}  // namespace costate
