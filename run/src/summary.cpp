// summary.json (Summary::ToJson): the one writer of a run's report.
#include "costate/run/summary.hpp"

#include "costate/run/json_writer.hpp"

namespace costate {

const char* ToString(RunStatus status) {
  switch (status) {
    case RunStatus::kConverged: return "converged";
    case RunStatus::kNotConverged: return "not converged";
    case RunStatus::kMinimumPrincipleViolated: return "minimum principle violated";
    case RunStatus::kNotASolution: return "not a solution";
    case RunStatus::kInterrupted: return "interrupted";
    case RunStatus::kTimeLimitReached: return "time limit reached";
  }
  return "?";
}

std::string Summary::ToJson() const {
  auto fields = [](JsonWriter& j, const std::string& key, const std::vector<std::pair<std::string, double>>& values) {
    j.BeginObject(key);
    for (const auto& [name, value] : values) j.Field(name, value);
    j.EndObject();
  };
  JsonWriter j;
  j.BeginObject();
  j.Field("status", ToString(status));
  j.Field("solver_status", ToString(last_solve.status));
  j.Field("message", message);
  j.BeginObject("model").Field("name", model.name).Field("file", model.file).Field("hash", model.hash)
      .Field("plugin", model.plugin).EndObject();
  j.BeginObject("objective");
  if (objective_ok)
    j.Field("total", objective.total).Field("integral", objective.integral).Field("penalty", objective.penalty)
        .Field("initial", objective.initial).Field("final", objective.final_value);
  else
    j.Field("error", objective_error);
  j.EndObject();
  if (free_final) j.Field("final_value_of_" + independent, final_value);
  fields(j, "parameters", parameters);
  fields(j, "constants", constants);
  fields(j, "sensitivity_dJ_dc", sensitivity);
  j.BeginObject("mesh").Field("intervals", intervals).Field("unknowns", unknowns)
      .Field("jacobian_nonzeros", jacobian_nonzeros).EndObject();
  j.BeginArray("continuation");
  for (const auto& s : continuation_steps)
    j.BeginObject().Field("phase", continuation_phase_names.size() > static_cast<size_t>(s.phase) ? continuation_phase_names[s.phase] : "")
        .Field("s", s.s).Field("converged", s.converged).Field("iterations", s.iterations).EndObject();
  j.EndArray();
  j.Field("total_iterations", total_iterations);
  j.BeginObject("start").Field("requested", start_requested).Field("used", start_used);
  j.BeginArray("notes");
  for (const auto& note : start_notes) j.Value(note);
  j.EndArray();
  j.EndObject();
  // The smallest eigenvalue of d2H/du2 over the mesh (Legendre-Clebsch) and where it occurs.
  const MinimumPrincipleCheck& minimum = minimum_principle;
  j.BeginObject("minimum_principle").Field("satisfied", minimum.ok);
  if (has_controls && minimum.interval >= 0)
    j.Field("min_eigenvalue_d2H_du2", minimum.min_eigenvalue).Field("interval", minimum.interval)
        .Field("at_" + independent, minimum.z).Field("control", minimum.control)
        .Field("violating_intervals", static_cast<int>(minimum.violating.size()));
  if (!minimum.ok) j.Field("message", minimum.message);
  j.EndObject();
  // The backend of the last solve: our status beside its own code, the options used, its figures.
  j.BeginObject("solver")
      .Field("name", last_solve.backend)
      .Field("status", ToString(last_solve.status))
      .Field("backend_code", last_solve.backend_code)
      .Field("backend_code_name", last_solve.backend_code_name)
      .Field("message", last_solve.message)
      .Field("iterations", last_solve.iterations)
      .Field("residual_evaluations", last_solve.residual_evaluations)
      .Field("jacobian_evaluations", last_solve.jacobian_evaluations)
      .Field("initial_scaled_residual", last_solve.initial_scaled_residual)
      .Field("final_scaled_residual", last_solve.final_scaled_residual);
  j.BeginObject("options");
  for (const auto& [name, value] : solver_options) j.Field(name, value);
  j.EndObject();
  fields(j, "details", last_solve.details);
  j.EndObject();
  j.BeginObject("timings_seconds").Field("setup", timings.setup).Field("generate", timings.generate)
      .Field("compile", timings.compile).Field("solve", timings.solve)
      .Field("evaluation", timings.evaluation).Field("solver", timings.solver)
      .Field("factorisation", timings.factorisation).Field("linear_solve", timings.linear_solve).EndObject();
  j.Field("peak_memory_mb", peak_memory_mb);
  j.EndObject();
  return j.str();
}

}  // namespace costate
