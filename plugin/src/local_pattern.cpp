#include "costate/local_pattern.hpp"

#include <numeric>

namespace costate {

std::vector<std::vector<int>> ControlDependence(const Problem& problem) {
  const int m = problem.NumControls(), ny = 2 * problem.NumStates();
  const BlockPattern& pdgdy = problem.Pattern(Block::kDgDy);
  const BlockPattern& pdgdu = problem.Pattern(Block::kDgDu);
  std::vector<std::vector<int>> columns(m);
  if (m == 0) return columns;
  // Union-find over control equations (0..m) and controls (m..2m).
  std::vector<int> parent(2 * m);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (int e = 0; e < pdgdu.nnz(); ++e) parent[find(pdgdu.row[e])] = find(m + pdgdu.col[e]);
  std::vector<std::vector<int>> dgdy_row_cols(m);
  for (int e = 0; e < pdgdy.nnz(); ++e) dgdy_row_cols[pdgdy.row[e]].push_back(pdgdy.col[e]);
  for (int l = 0; l < m; ++l) {
    std::vector<char> used(ny, 0);
    for (int i = 0; i < m; ++i) {
      if (find(i) != find(m + l)) continue;
      for (int j : dgdy_row_cols[i]) used[j] = 1;
    }
    for (int j = 0; j < ny; ++j)
      if (used[j]) columns[l].push_back(j);
  }
  return columns;
}

std::vector<char> PointJacobianMask(const Problem& problem, const std::vector<std::vector<int>>& control_dependence) {
  const int ny = 2 * problem.NumStates();
  std::vector<char> mask(static_cast<size_t>(ny) * ny, 0);
  auto add = [&](int r, int c) { mask[static_cast<size_t>(c) * ny + r] = 1; };
  for (Block b : {Block::kM, Block::kDMvDy, Block::kDnDy}) {
    const BlockPattern& p = problem.Pattern(b);
    for (int e = 0; e < p.nnz(); ++e) add(p.row[e], p.col[e]);
  }
  const BlockPattern& pdndu = problem.Pattern(Block::kDnDu);
  for (int e = 0; e < pdndu.nnz(); ++e)
    for (int j : control_dependence[pdndu.col[e]]) add(pdndu.row[e], j);
  return mask;
}

}  // namespace costate
