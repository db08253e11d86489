// Solver backends by name at run time. Built in: newton (the default, adapters/newton), kinsol (SUNDIALS), ceres; a backend
// whose library was not built is still listed, unavailable, with the reason.
//
//   for (const costate::BackendInfo& b : costate::ListBackends())
//     std::cout << b.name << (b.available ? "" : " (unavailable: " + b.reason + ")") << "\n";
//   std::string why;
//   auto backend = costate::MakeBackend("kinsl", &why);   // nullptr, why = "unknown solver 'kinsl' (did you mean 'kinsol'?)"
//
// Another backend (e.g. ipopt) is added with one line in registry.cpp's table, or at run time with
// RegisterBackend.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "costate/registry/backend.hpp"

namespace costate {

constexpr const char* kDefaultBackend = "newton";

struct BackendInfo {
  std::string name;
  std::string description;
  bool available = false;
  std::string reason;  // why not, when unavailable
};

using BackendFactory = std::function<std::unique_ptr<SolverBackend>()>;

// In registration order: newton, kinsol, ceres, then any registered at run time.
std::vector<std::string> BackendNames();
std::vector<BackendInfo> ListBackends();
// A fresh backend with default options; nullptr with *why for an unknown name (with the nearest
// names). An unavailable backend is returned too: its Available() says why, its Solve returns
// SolveStatus::kUnavailable.
std::unique_ptr<SolverBackend> MakeBackend(const std::string& name, std::string* why = nullptr);
// Adds a backend, or replaces the factory of an existing name. False for an empty name or factory.
bool RegisterBackend(const std::string& name, BackendFactory factory);

}  // namespace costate
