#include "costate/registry/registry.hpp"

#include <mutex>

#include "costate/ceres/ceres_backend.hpp"
#include "costate/ipopt/ipopt_backend.hpp"
#include "costate/kinsol/kinsol_backend.hpp"
#include "costate/newton/newton_backend.hpp"

namespace costate {

namespace {

struct Entry {
  std::string name;
  BackendFactory factory;
};

std::mutex& RegistryMutex() {
  static std::mutex m;
  return m;
}

// The built-in backends, in the order `costate solvers` lists them. A new backend adds one line.
std::vector<Entry>& Registry() {
  static std::vector<Entry> entries = {
      {"newton", [] { return std::unique_ptr<SolverBackend>(new NewtonBackend()); }},
      {"kinsol", [] { return std::unique_ptr<SolverBackend>(new KinsolBackend()); }},
      {"ceres", [] { return std::unique_ptr<SolverBackend>(new CeresBackend()); }},
      {"ipopt", [] { return std::unique_ptr<SolverBackend>(new IpoptBackend()); }},
  };
  return entries;
}

}  // namespace

std::vector<std::string> BackendNames() {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  std::vector<std::string> names;
  for (const auto& e : Registry()) names.push_back(e.name);
  return names;
}

std::vector<BackendInfo> ListBackends() {
  std::vector<BackendInfo> list;
  for (const std::string& name : BackendNames()) {
    std::unique_ptr<SolverBackend> b = MakeBackend(name);
    BackendInfo info;
    info.name = name;
    if (b) {
      info.description = b->Description();
      info.available = b->Available(&info.reason);
    } else {
      info.reason = "its factory failed";
    }
    list.push_back(info);
  }
  return list;
}

std::unique_ptr<SolverBackend> MakeBackend(const std::string& name, std::string* why) {
  BackendFactory factory;
  {
    std::lock_guard<std::mutex> lock(RegistryMutex());
    for (const auto& e : Registry())
      if (e.name == name) factory = e.factory;
  }
  if (!factory) {
    if (why) *why = "unknown solver '" + name + "'" + NearestNames(name, BackendNames(), 3);
    return nullptr;
  }
  try {
    std::unique_ptr<SolverBackend> b = factory();
    if (!b && why) *why = "the factory of solver '" + name + "' returned nothing";
    return b;
  } catch (const std::exception& e) {
    if (why) *why = "solver '" + name + "' could not be created: " + e.what();
    return nullptr;
  }
}

bool RegisterBackend(const std::string& name, BackendFactory factory) {
  if (name.empty() || !factory) return false;
  std::lock_guard<std::mutex> lock(RegistryMutex());
  for (auto& e : Registry())
    if (e.name == name) {
      e.factory = std::move(factory);
      return true;
    }
  Registry().push_back({name, std::move(factory)});
  return true;
}

}  // namespace costate
