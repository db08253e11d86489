// Loading a generated model plugin (a shared library implementing costate/abi.h).
//
// Load() dlopens the file, looks up COSTATE_ENTRY_SYMBOL and checks the table it returns against
// the ABI contract before anything evaluates it: ABI version, struct size, every function pointer
// and name array that the model's dimensions require, and the well-formedness of every sparsity
// pattern (sizes, indices in range, compressed-column order, no duplicates). Every rejection is a
// PluginError whose message names the file.
//
//   costate::Plugin plugin = costate::Plugin::Load("build/models/dadebo_3f2a.so", expected_hash);
//   const costate_model& model = plugin.Model();
//
// Beware (docs/architecture.md "Toolchain facts"): dlopen of a path that is already open returns the library loaded
// first, even if the file changed since; give each build of a plugin a unique file name.
#pragma once

#include <string>

#include "costate/abi.h"
#include "costate/errors.hpp"

namespace costate {

class Plugin {
 public:
  // Throws PluginError. An empty expected_hash skips the staleness check.
  static Plugin Load(const std::string& path, const std::string& expected_hash = "");

  ~Plugin();
  Plugin(Plugin&& other) noexcept;
  Plugin& operator=(Plugin&& other) noexcept;
  Plugin(const Plugin&) = delete;
  Plugin& operator=(const Plugin&) = delete;

  const costate_model& Model() const { return *model_; }
  const std::string& Path() const { return path_; }

 private:
  Plugin(void* handle, const costate_model* model, std::string path);
  void* handle_ = nullptr;
  const costate_model* model_ = nullptr;
  std::string path_;
};

// The checks of Load() after the table is found, usable on any table (e.g. one built in memory by
// the generator's tests). `origin` names the table in messages ("plugin <origin> ..."). Does not
// check the hash. Throws PluginError.
void ValidateModel(const costate_model& model, const std::string& origin);

}  // namespace costate
