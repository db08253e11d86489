// A model's data functions on a mesh, shared by the collocation (Discretisation) and the direct
// transcription: the checks that the mesh spans the model's domain and that every data function
// has a table covering it, and the tables' values and derivatives at the nodes and midpoints.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "costate/data_table.hpp"
#include "costate/mesh.hpp"
#include "costate/problem.hpp"

namespace costate {

// InputError naming the spans, the unknown or missing data function, or the table that does not
// cover the mesh. `constants` fix the domain's end of `domain: [0, L]`.
void CheckMeshAndTables(const Problem& problem, const Mesh& mesh, const std::vector<double>& constants,
                        const std::map<std::string, DataTable>& tables);

// d and dd/dz of every data function (NumData() values per point, point-major) at the nodes and at
// the midpoints of the intervals. The tables must have passed CheckMeshAndTables.
struct MeshData {
  std::vector<double> d_node, dd_node, d_mid, dd_mid;
};
MeshData EvaluateMeshData(const Problem& problem, const Mesh& mesh, const std::map<std::string, DataTable>& tables);

}  // namespace costate
