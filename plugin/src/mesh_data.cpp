#include "costate/mesh_data.hpp"

#include <algorithm>
#include <cmath>

#include "costate/did_you_mean.hpp"
#include "costate/errors.hpp"
#include "costate/plugin_output.hpp"

namespace costate {

void CheckMeshAndTables(const Problem& problem, const Mesh& mesh, const std::vector<double>& constants,
                        const std::map<std::string, DataTable>& tables) {
  const double begin = problem.MeshBegin(), end = problem.MeshEnd(constants);
  const double tol = 1e-12 * std::max({std::fabs(begin), std::fabs(end), end - begin});
  if (std::fabs(mesh.Begin() - begin) > tol || std::fabs(mesh.End() - end) > tol)
    throw InputError("the mesh spans [" + ShortNumber(mesh.Begin()) + ", " + ShortNumber(mesh.End()) + "] but model '" +
                     problem.Name() + "' is posed on [" + ShortNumber(begin) + ", " + ShortNumber(end) + "]" +
                     (problem.FreeFinal() ? " (free final value: the normalised domain)" : ""));
  for (const auto& entry : tables)
    if (problem.FindData(entry.first) < 0)
      throw InputError("a table is given for unknown data function '" + entry.first + "' of model '" + problem.Name() + "'" +
                       Suggestion(entry.first, problem.DataNames()));
  for (const std::string& name : problem.DataNames()) {
    const auto it = tables.find(name);
    if (it == tables.end()) throw InputError("no table for data function '" + name + "' of model '" + problem.Name() + "'");
    const DataTable& t = it->second;
    if (!t.Covers(mesh.Begin()) || !t.Covers(mesh.End()))
      throw InputError("the table for data function '" + name + "' (" + t.Origin() + ") covers [" + ShortNumber(t.Begin()) +
                       ", " + ShortNumber(t.End()) + "] but the mesh spans [" + ShortNumber(mesh.Begin()) + ", " +
                       ShortNumber(mesh.End()) + "]");
  }
}

MeshData EvaluateMeshData(const Problem& problem, const Mesh& mesh, const std::map<std::string, DataTable>& tables) {
  const int intervals = mesh.Intervals(), nd = problem.NumData();
  MeshData data;
  data.d_node.assign(static_cast<size_t>(intervals + 1) * nd, 0.0);
  data.dd_node.assign(data.d_node.size(), 0.0);
  data.d_mid.assign(static_cast<size_t>(intervals) * nd, 0.0);
  data.dd_mid.assign(data.d_mid.size(), 0.0);
  for (int j = 0; j < nd; ++j) {
    const DataTable& t = tables.at(problem.DataNames()[j]);
    for (int k = 0; k <= intervals; ++k) t.Evaluate(mesh.Node(k), &data.d_node[k * nd + j], &data.dd_node[k * nd + j]);
    for (int k = 0; k < intervals; ++k) t.Evaluate(mesh.Midpoint(k), &data.d_mid[k * nd + j], &data.dd_mid[k * nd + j]);
  }
  return data;
}

}  // namespace costate
