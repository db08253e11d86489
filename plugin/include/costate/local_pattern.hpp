// The sparsity of the derivatives at one point, shared by the collocation's interval blocks
// (Discretisation) and the shooting's DAE Jacobian (IDAS): the controls eliminated by the implicit
// function theorem, du/dy = -(dg/du)^{-1} dg/dy (method.md section 3), couple y through dn/du.
#pragma once

#include <vector>

#include "costate/problem.hpp"

namespace costate {

// Per control l, the columns j of y that du_l/dy_j can depend on. After permutations dg/du is
// block diagonal over the connected components of its bipartite row/column graph, and so is its
// inverse (rows and columns exchanged): (dg/du)^{-1}_{l,i} can be non-zero only when control l and
// control equation i share a component. A superset, exact for the usual diagonal dg/du.
std::vector<std::vector<int>> ControlDependence(const Problem& problem);

// The union of the patterns of M, d(Mv)/dy, dn/dy and dn/du du/dy at a point: a 2n x 2n mask,
// column-major (mask[c * 2n + r]).
std::vector<char> PointJacobianMask(const Problem& problem, const std::vector<std::vector<int>>& control_dependence);

}  // namespace costate
