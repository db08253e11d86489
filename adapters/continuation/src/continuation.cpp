#include "costate/continuation/continuation.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <ostream>
#include <sstream>

namespace costate {
namespace {

bool EqualsIgnoringCase(const std::string& a, const char* b) {
  size_t i = 0;
  for (; i < a.size() && b[i] != '\0'; ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  }
  return i == a.size() && b[i] == '\0';
}

std::string FormatDouble(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// Steps closer than this to s = 1 land on 1: a last sliver of a step would cost a whole solve.
constexpr double kEndSnap = 1e-9;

}  // namespace

const char* ToString(Blend blend) {
  switch (blend) {
    case Blend::kLinear: return "linear";
    case Blend::kGeometric: return "geometric";
  }
  return "unknown";
}

bool FromString(const std::string& name, Blend* blend) {
  for (Blend b : {Blend::kLinear, Blend::kGeometric}) {
    if (EqualsIgnoringCase(name, ToString(b))) {
      *blend = b;
      return true;
    }
  }
  return false;
}

double ContinuationParameter::ValueAt(double s) const {
  if (s <= 0.0) return start;
  if (s >= 1.0) return end;
  if (blend == Blend::kGeometric) return start * std::pow(end / start, s);
  return start + s * (end - start);
}

const char* ToString(ContinuationStatus status) {
  switch (status) {
    case ContinuationStatus::kCompleted: return "Completed";
    case ContinuationStatus::kStepTooSmall: return "StepTooSmall";
    case ContinuationStatus::kStartFailed: return "StartFailed";
    case ContinuationStatus::kSolveLimit: return "SolveLimit";
    case ContinuationStatus::kParameterRejected: return "ParameterRejected";
    case ContinuationStatus::kInvalidInput: return "InvalidInput";
  }
  return "Unknown";
}

bool FromString(const std::string& name, ContinuationStatus* status) {
  for (ContinuationStatus s : {ContinuationStatus::kCompleted, ContinuationStatus::kStepTooSmall,
                               ContinuationStatus::kStartFailed, ContinuationStatus::kSolveLimit,
                               ContinuationStatus::kParameterRejected, ContinuationStatus::kInvalidInput}) {
    if (EqualsIgnoringCase(name, ToString(s))) {
      *status = s;
      return true;
    }
  }
  return false;
}

bool ContinuationOptions::Set(const std::string& name, double value, std::string* why) {
  ContinuationOptions changed = *this;
  const std::map<std::string, double*> reals = {{"initial_step", &changed.initial_step},
                                                {"min_step", &changed.min_step},
                                                {"max_step", &changed.max_step},
                                                {"growth_factor", &changed.growth_factor},
                                                {"reduction_factor", &changed.reduction_factor},
                                                {"path_tolerance", &changed.path_tolerance}};
  const std::map<std::string, int*> integers = {{"quick_iterations", &changed.quick_iterations},
                                                {"slow_iterations", &changed.slow_iterations},
                                                {"max_solves", &changed.max_solves}};
  if (auto it = reals.find(name); it != reals.end()) {
    *it->second = value;
  } else if (auto jt = integers.find(name); jt != integers.end()) {
    if (value != std::floor(value) || std::abs(value) > 1e9) {
      *why = "continuation option '" + name + "' needs an integer, got " + FormatDouble(value);
      return false;
    }
    *jt->second = static_cast<int>(value);
  } else {
    std::string names;
    for (const auto& entry : reals) names += (names.empty() ? "" : ", ") + entry.first;
    for (const auto& entry : integers) names += ", " + entry.first;
    *why = "unknown continuation option '" + name + "' (one of: " + names + ")";
    return false;
  }
  if (!changed.IsValid(why)) return false;
  *this = changed;
  return true;
}

bool ContinuationOptions::IsValid(std::string* why) const {
  std::ostringstream out;
  if (!(initial_step > 0.0 && initial_step <= 1.0)) {
    out << "ContinuationOptions::initial_step must be in (0, 1], got " << initial_step;
  } else if (!(min_step > 0.0 && min_step <= initial_step)) {
    out << "ContinuationOptions::min_step must be in (0, initial_step], got " << min_step;
  } else if (!(max_step >= initial_step && max_step <= 1.0)) {
    out << "ContinuationOptions::max_step must be in [initial_step, 1], got " << max_step;
  } else if (!(growth_factor >= 1.0) || !std::isfinite(growth_factor)) {
    out << "ContinuationOptions::growth_factor must be at least 1, got " << growth_factor;
  } else if (!(reduction_factor > 0.0 && reduction_factor < 1.0)) {
    out << "ContinuationOptions::reduction_factor must be in (0, 1), got " << reduction_factor;
  } else if (quick_iterations < 0) {
    out << "ContinuationOptions::quick_iterations must be non-negative, got " << quick_iterations;
  } else if (slow_iterations < 0) {
    out << "ContinuationOptions::slow_iterations must be non-negative, got " << slow_iterations;
  } else if (max_solves < 1) {
    out << "ContinuationOptions::max_solves must be at least 1, got " << max_solves;
  } else if (!(path_tolerance >= 0.0 && path_tolerance < 1.0)) {
    out << "ContinuationOptions::path_tolerance must be in [0, 1), got " << path_tolerance;
  } else if (print_level < 0 || print_level > 1) {
    out << "ContinuationOptions::print_level must be 0 or 1, got " << print_level;
  } else {
    return true;
  }
  if (why) *why = out.str();
  return false;
}

std::function<SolveOutcome(std::vector<double>* z)> NewtonSolveFrom(NewtonSolver* solver, NonlinearSystem* system,
                                                                    NewtonSummary* last_summary) {
  return [solver, system, last_summary](std::vector<double>* z) {
    NewtonSummary summary = solver->Solve(*system, z);
    SolveOutcome outcome;
    outcome.converged = summary.Converged();
    outcome.iterations = summary.iterations;
    if (!outcome.converged) outcome.message = std::string(ToString(summary.status)) + ": " + summary.message;
    if (last_summary) *last_summary = std::move(summary);
    return outcome;
  };
}

std::string ContinuationSummary::BriefReport() const {
  std::ostringstream out;
  out << "Continuation: " << ToString(status) << " after " << solves << " solves, " << total_iterations
      << " Newton iterations, " << phases.size() << " phase" << (phases.size() == 1 ? "" : "s");
  if (status != ContinuationStatus::kCompleted && !message.empty()) out << ": " << message;
  return out.str();
}

std::string ContinuationSummary::FullReport() const {
  std::ostringstream out;
  out << BriefReport() << "\n";
  char line[256];
  out << "phase                       s reached  accepted  rejected  iterations\n";
  for (const ContinuationPhaseReport& p : phases) {
    std::snprintf(line, sizeof line, "%-26.26s  %9.4f  %8d  %8d  %10d%s\n", p.name.c_str(), p.s_reached,
                  p.accepted_steps, p.rejected_steps, p.newton_iterations, p.completed ? "" : "  (not completed)");
    out << line;
  }
  out << "phase  solve          s       step  iterations  result\n";
  for (size_t i = 0; i < steps.size(); ++i) {
    const ContinuationStep& st = steps[i];
    std::snprintf(line, sizeof line, "%5d  %5zu  %9.6f  %9.3e  %10d  %s\n", st.phase, i, st.s, st.step,
                  st.iterations, st.converged ? "converged" : ("failed: " + st.message).c_str());
    out << line;
  }
  return out.str();
}

ContinuationSummary RunContinuation(const ContinuationOptions& options, const std::vector<ContinuationPhase>& phases,
                                    const ContinuationCallbacks& callbacks, std::vector<double>* z) {
  ContinuationSummary summary;
  std::ostream* log = options.print_level > 0 ? options.log : nullptr;
  auto finish = [&](ContinuationStatus status, std::string message) -> ContinuationSummary& {
    summary.status = status;
    summary.message = std::move(message);
    if (log) *log << summary.BriefReport() << "\n";
    return summary;
  };

  // ---- Validation: everything wrong here is the caller's setup, reported before any solve.
  std::string why;
  if (!options.IsValid(&why)) return finish(ContinuationStatus::kInvalidInput, why);
  if (!callbacks.set_parameter || !callbacks.solve_from) {
    return finish(ContinuationStatus::kInvalidInput, "ContinuationCallbacks need both set_parameter and solve_from");
  }
  if (!z) return finish(ContinuationStatus::kInvalidInput, "no start vector given");
  for (const ContinuationPhase& phase : phases) {
    if (!(phase.initial_step >= 0.0 && phase.initial_step <= 1.0)) {
      return finish(ContinuationStatus::kInvalidInput, "phase '" + phase.name + "': initial_step must be in [0, 1], got " +
                                                           FormatDouble(phase.initial_step));
    }
    if (!(phase.min_step >= 0.0 && phase.min_step <= 1.0)) {
      return finish(ContinuationStatus::kInvalidInput, "phase '" + phase.name + "': min_step must be in [0, 1], got " +
                                                           FormatDouble(phase.min_step));
    }
    for (const ContinuationParameter& p : phase.parameters) {
      const std::string where = "phase '" + phase.name + "', parameter '" + p.name + "'";
      if (p.name.empty()) return finish(ContinuationStatus::kInvalidInput, "phase '" + phase.name + "': a parameter has no name");
      if (!std::isfinite(p.start) || !std::isfinite(p.end)) {
        return finish(ContinuationStatus::kInvalidInput, where + ": start and end must be finite");
      }
      if (p.blend == Blend::kGeometric && !(p.start * p.end > 0.0)) {
        return finish(ContinuationStatus::kInvalidInput,
                      where + ": a geometric blend needs start and end of the same sign and non-zero, got " +
                          FormatDouble(p.start) + " and " + FormatDouble(p.end));
      }
    }
  }

  // Values currently set in the problem, and those the accepted solution belongs to.
  std::map<std::string, double> current, accepted;
  auto set_one = [&](const std::string& name, double value, std::string* message) -> bool {
    bool ok = false;
    try {
      ok = callbacks.set_parameter(name, value, message);
    } catch (const std::exception& e) {
      *message = std::string("set_parameter threw: ") + e.what();
      ok = false;
    } catch (...) {
      *message = "set_parameter threw an unknown exception";
      ok = false;
    }
    if (ok) current[name] = value;
    return ok;
  };
  auto set_phase = [&](const ContinuationPhase& phase, double s, std::string* message) -> bool {
    for (const ContinuationParameter& p : phase.parameters) {
      std::string reason;
      if (!set_one(p.name, p.ValueAt(s), &reason)) {
        *message = "parameter '" + p.name + "' = " + FormatDouble(p.ValueAt(s)) + " rejected" +
                   (reason.empty() ? std::string() : ": " + reason);
        return false;
      }
    }
    return true;
  };
  // Puts the problem back to the parameter values of the last accepted solution.
  auto restore_parameters = [&]() {
    for (const auto& entry : accepted) {
      auto it = current.find(entry.first);
      if (it == current.end() || it->second != entry.second) {
        std::string ignored;
        set_one(entry.first, entry.second, &ignored);
      }
    }
  };
  std::vector<double> z_accepted = *z;
  std::vector<double> z_try;
  auto solve = [&](int phase_index, double s, double step) -> bool {
    z_try = z_accepted;
    if (callbacks.before_solve) callbacks.before_solve(phase_index + 1 < static_cast<int>(phases.size()) || s < 1.0);
    SolveOutcome outcome;
    try {
      outcome = callbacks.solve_from(&z_try);
    } catch (const std::exception& e) {
      outcome = SolveOutcome{false, 0, std::string("solve_from threw: ") + e.what()};
    } catch (...) {
      outcome = SolveOutcome{false, 0, "solve_from threw an unknown exception"};
    }
    ++summary.solves;
    summary.total_iterations += outcome.iterations;
    ContinuationPhaseReport& report = summary.phases.back();
    report.newton_iterations += outcome.iterations;
    ContinuationStep record;
    record.phase = phase_index;
    record.s = s;
    record.step = step;
    record.converged = outcome.converged;
    record.iterations = outcome.iterations;
    record.message = outcome.message;
    summary.steps.push_back(record);
    if (log) {
      char line[256];
      std::snprintf(line, sizeof line, "continuation phase %d (%s)  s %9.6f  step %9.3e  iterations %4d  %s\n",
                    phase_index, report.name.c_str(), s, step, outcome.iterations,
                    outcome.converged ? "converged" : "failed");
      *log << line;
    }
    if (outcome.converged) {
      z_accepted.swap(z_try);
      accepted = current;
      report.s_reached = s;
    }
    return outcome.converged;
  };

  for (size_t index = 0; index < phases.size(); ++index) {
    const ContinuationPhase& phase = phases[index];
    const int phase_index = static_cast<int>(index);
    ContinuationPhaseReport report;
    report.name = phase.name;
    summary.phases.push_back(report);

    // A later phase starts where the previous one ended unless its start values say otherwise.
    bool solve_first = index == 0 && options.solve_at_start;
    for (const ContinuationParameter& p : phase.parameters) {
      auto it = current.find(p.name);
      if (index > 0 && (it == current.end() || it->second != p.start)) solve_first = true;
    }
    std::string message;
    if (!set_phase(phase, 0.0, &message)) {
      restore_parameters();
      *z = z_accepted;
      return finish(ContinuationStatus::kParameterRejected, "phase '" + phase.name + "' at s = 0: " + message);
    }
    if (solve_first) {
      if (summary.solves >= options.max_solves) {
        restore_parameters();
        *z = z_accepted;
        return finish(ContinuationStatus::kSolveLimit, "solve limit reached before phase '" + phase.name + "'");
      }
      if (!solve(phase_index, 0.0, 0.0)) {
        restore_parameters();
        *z = z_accepted;
        return finish(ContinuationStatus::kStartFailed,
                      "phase '" + phase.name + "': the solve at s = 0 failed: " + summary.steps.back().message);
      }
      summary.phases.back().accepted_steps++;
    } else {
      accepted = current;  // the solution of the previous phase belongs to these values too
    }

    double s = 0.0;
    int slow_after_shrink = 0;  // iterations of the slow solve that last shortened the step (0: none since a quick one)
    const double min_step = phase.min_step > 0.0 ? phase.min_step : options.min_step;
    double step = phase.initial_step > 0.0 ? std::clamp(phase.initial_step, options.min_step, options.max_step)
                                            : options.initial_step;
    while (s < 1.0) {
      if (summary.solves >= options.max_solves) {
        restore_parameters();
        *z = z_accepted;
        return finish(ContinuationStatus::kSolveLimit, "phase '" + phase.name + "' stopped at s = " + FormatDouble(s) +
                                                           ": " + std::to_string(options.max_solves) +
                                                           " solves reached");
      }
      double s_try = s + step;
      if (s_try >= 1.0 - kEndSnap) s_try = 1.0;
      const double actual_step = s_try - s;
      if (!set_phase(phase, s_try, &message)) {
        restore_parameters();
        *z = z_accepted;
        return finish(ContinuationStatus::kParameterRejected,
                      "phase '" + phase.name + "' at s = " + FormatDouble(s_try) + ": " + message);
      }
      if (solve(phase_index, s_try, actual_step)) {
        s = s_try;
        summary.phases.back().accepted_steps++;
        const int iterations = summary.steps.back().iterations;
        if (iterations <= options.quick_iterations) {
          step = std::min(options.max_step, step * options.growth_factor);
          slow_after_shrink = 0;
        } else if (options.slow_iterations > 0 && iterations > options.slow_iterations &&
                   (slow_after_shrink == 0 || iterations < slow_after_shrink)) {
          // A slow solve predicts a slow next one at the same step: shorten it, as long as the
          // last shortening made the solves quicker (a phase whose solves cost the same at any
          // step would otherwise creep to min_step).
          step = std::max(actual_step * options.reduction_factor, min_step);
          slow_after_shrink = iterations;
        }
        continue;
      }
      summary.phases.back().rejected_steps++;
      step = actual_step * options.reduction_factor;
      if (step < min_step) {
        restore_parameters();
        *z = z_accepted;
        return finish(ContinuationStatus::kStepTooSmall,
                      "phase '" + phase.name + "' stopped at s = " + FormatDouble(s) + " (step " +
                          FormatDouble(step) + " below min_step " + FormatDouble(min_step) +
                          "); last solve: " + summary.steps.back().message);
      }
    }
    summary.phases.back().completed = true;
    summary.phases.back().s_reached = 1.0;
  }
  *z = z_accepted;
  return finish(ContinuationStatus::kCompleted, "");
}

}  // namespace costate
