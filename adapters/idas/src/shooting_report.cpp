// The parts of the shooting verification that need no integrator (shooting_verification.hpp): the
// options, the setup checks and the report; built with and without SUNDIALS.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "costate/did_you_mean.hpp"
#include "costate/errors.hpp"
#include "costate/plugin_output.hpp"
#include "costate/idas/shooting_verification.hpp"

namespace costate {

void ShootingOptions::Validate() const {
  if (window < 1) throw InputError("shooting window must be at least 1 interval (got " + std::to_string(window) + ")");
  if (!(rtol > 0.0) || !std::isfinite(rtol)) throw InputError("shooting rtol must be positive (got " + ShortNumber(rtol) + ")");
  if (!(atol > 0.0) || !std::isfinite(atol)) throw InputError("shooting atol must be positive (got " + ShortNumber(atol) + ")");
  if (!(threshold > 0.0)) throw InputError("shooting threshold must be positive (got " + ShortNumber(threshold) + ")");
  if (max_steps < 1) throw InputError("shooting max_steps must be at least 1");
  if (control_max_iterations < 1 || !(control_tolerance > 0.0))
    throw InputError("shooting control_max_iterations >= 1 and control_tolerance > 0 are required");
}

ShootingVerification::ShootingVerification(Problem problem, std::vector<double> constants, DataTables data,
                                           ShootingOptions options)
    : problem_(std::move(problem)), constants_(std::move(constants)), data_(std::move(data)), options_(options) {
  options_.Validate();
  if (constants_.empty()) constants_ = problem_.DefaultConstants();
  if (static_cast<int>(constants_.size()) != problem_.NumConstants())
    throw InputError("model '" + problem_.Name() + "' has " + std::to_string(problem_.NumConstants()) + " constants, " +
                     std::to_string(constants_.size()) + " values were given");
  for (size_t i = 0; i < constants_.size(); ++i)
    if (!std::isfinite(constants_[i]))
      throw InputError("constant '" + problem_.Constants()[i].name + "' must be finite");
  for (const auto& entry : data_)
    if (problem_.FindData(entry.first) < 0)
      throw InputError("a table is given for unknown data function '" + entry.first + "' of model '" + problem_.Name() +
                       "'" + Suggestion(entry.first, problem_.DataNames()));
  for (const std::string& name : problem_.DataNames()) {
    const auto it = data_.find(name);
    if (it == data_.end()) throw InputError("no table for data function '" + name + "' of model '" + problem_.Name() + "'");
    if (!it->second.Covers(problem_.MeshBegin()) || !it->second.Covers(problem_.MeshEnd(constants_)))
      throw InputError("the table for data function '" + name + "' (" + it->second.Origin() + ") covers [" +
                       ShortNumber(it->second.Begin()) + ", " + ShortNumber(it->second.End()) + "] but the domain is [" +
                       ShortNumber(problem_.MeshBegin()) + ", " + ShortNumber(problem_.MeshEnd(constants_)) + "]");
  }
}

ShootingVerification::~ShootingVerification() = default;

void ShootingVerification::SetOptions(const ShootingOptions& options) {
  options.Validate();
  options_ = options;
}

std::vector<int> ShootingReport::WindowsContaining(int node) const {
  std::vector<int> out;
  for (const ShootingWindow& w : windows)
    if (w.first_node <= node && node <= w.last_node) out.push_back(w.index);
  return out;
}

std::string ShootingReport::Table() const {
  std::ostringstream s;
  char line[256];
  std::snprintf(line, sizeof line, "%6s  %-11s  %12s  %12s  %10s  %10s  %10s  %-16s  %6s  %s\n", "window", "nodes", "from",
                "to", "max", "rms", "end", "worst", "steps", "status");
  s << line;
  for (const ShootingWindow& w : windows) {
    const std::string nodes = std::to_string(w.first_node) + "-" + std::to_string(w.last_node);
    const std::string worst = w.ok && w.worst_node >= 0 ? w.worst_name + " @" + std::to_string(w.worst_node) : "";
    if (w.ok)
      std::snprintf(line, sizeof line, "%6d  %-11s  %12.6g  %12.6g  %10.3e  %10.3e  %10.3e  %-16s  %6ld  ok\n", w.index,
                    nodes.c_str(), w.z_begin, w.z_end, w.max_defect, w.rms_defect, w.end_defect, worst.c_str(), w.steps);
    else
      std::snprintf(line, sizeof line, "%6d  %-11s  %12.6g  %12.6g  %10s  %10s  %10s  %-16s  %6ld  %s\n", w.index,
                    nodes.c_str(), w.z_begin, w.z_end, "-", "-", "-", "", w.steps, w.flag.c_str());
    s << line;
  }
  s << "overall: " << message << "\n";
  s << "boundary conditions (not part of the verdict): max |bc| = " << ShortNumber(boundary_residual, 3)
    << (boundary_worst.empty() ? "" : " (" + boundary_worst + ")") << "\n";
  for (const ShootingWindow& w : windows)
    if (!w.ok) s << "  " << w.message << "\n";
  return s.str();
}

}  // namespace costate
