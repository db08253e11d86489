// The necessary conditions of optimality and their Jacobians (method.md sections 2 and 3).
//
// Only T and n are derived from the model: M = [[T, -A^T], [A, 0]] reuses A as written (the
// structural saving of the paper, section 2). Jacobians differentiate each expression only with
// respect to the symbols it contains, which keeps generation time near the number of non-zeros.
#include <algorithm>
#include <set>

#include "costate/abi.h"
#include "costate/symbolic/ocp.hpp"

namespace costate::symbolic {

using GiNaC::ex;
using GiNaC::exmap;
using GiNaC::matrix;
using GiNaC::realsymbol;
using GiNaC::ex_to;
using GiNaC::function;
using GiNaC::is_a;
using GiNaC::numeric;

namespace {

// Indices into `vars` of the variables that occur in e.
std::vector<int> Occurring(const ex& e, const std::map<ex, int, GiNaC::ex_is_less>& index) {
  std::set<int> found;
  for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it)
    if (GiNaC::is_a<GiNaC::symbol>(*it)) {
      auto pos = index.find(*it);
      if (pos != index.end()) found.insert(pos->second);
    }
  return {found.begin(), found.end()};
}

matrix Jacobian(const std::vector<ex>& f, const std::vector<realsymbol>& vars) {
  matrix J(static_cast<unsigned>(f.size()), static_cast<unsigned>(vars.size()));
  if (vars.empty() || f.empty()) return J;
  std::map<ex, int, GiNaC::ex_is_less> index;
  for (size_t k = 0; k < vars.size(); ++k) index[vars[k]] = static_cast<int>(k);
  for (size_t i = 0; i < f.size(); ++i)
    for (int k : Occurring(f[i], index)) J(i, k) = f[i].diff(vars[k]);
  return J;
}

std::vector<realsymbol> Concat(const std::vector<realsymbol>& a, const std::vector<realsymbol>& b) {
  std::vector<realsymbol> out(a);
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

bool HasAny(const ex& e, const std::vector<realsymbol>& syms) {
  for (const auto& s : syms)
    if (e.has(s)) return true;
  return false;
}

// Closed-form controls (method.md sections 3 and 5), or an empty vector if there is none:
// (a) every control has a bound whose penalty enters g_j as scale * P'(u_j) plus a control-free rest;
// (b) otherwise g is linear in u and dg/du is symbolically invertible.
std::vector<ex> ClosedFormControls(const Ocp& ocp) {
  const int m = ocp.m();
  std::vector<ex> u(m);
  bool penalty_form = static_cast<int>(ocp.control_bounds.size()) == m;
  if (penalty_form) {
    exmap zero;
    for (const auto& s : ocp.u) zero[s] = 0;
    for (const auto& bound : ocp.control_bounds) {
      const int j = bound.control;
      ex rest = ocp.g[j] - bound.scale * bound.derivative;
      bool free_of_u = true;
      for (int k = 0; k < m && free_of_u; ++k)
        free_of_u = GiNaC::normal(rest.diff(ocp.u[k])).is_zero();
      // Substituting u = 0 makes the cancelling P' terms identical, so they vanish structurally.
      ex rest0 = free_of_u ? GiNaC::expand(rest.subs(zero)) : ex(0);
      if (!free_of_u || HasAny(rest0, ocp.u)) {
        penalty_form = false;
        break;
      }
      u[j] = bound.inverse(-rest0 / bound.scale);
    }
    if (penalty_form) return u;
  }
  for (unsigned i = 0; i < ocp.dg_du.rows(); ++i)
    for (unsigned k = 0; k < ocp.dg_du.cols(); ++k)
      if (HasAny(ocp.dg_du(i, k), ocp.u)) return {};
  if (m > 6) return {};  // symbolic inversion grows too fast; use the inner Newton
  exmap zero;
  for (const auto& s : ocp.u) zero[s] = 0;
  matrix rhs(m, 1), vars(m, 1);
  for (int j = 0; j < m; ++j) {
    rhs(j, 0) = -ocp.g[j].subs(zero);
    vars(j, 0) = ocp.u[j];
  }
  try {
    matrix sol = ocp.dg_du.solve(vars, rhs, GiNaC::solve_algo::gauss);
    for (int j = 0; j < m; ++j) {
      u[j] = GiNaC::normal(sol(j, 0));
      if (HasAny(u[j], ocp.u)) return {};
    }
  } catch (const std::exception&) {
    return {};  // singular dg/du: the inner Newton reports where
  }
  return u;
}

// True when e depends on u only through sin, cos or tan of k u + a, k a non-zero integer and a free
// of u: then e(u + 2 pi) = e(u).
bool PeriodicIn(const ex& e, const realsymbol& u) {
  if (!e.has(u)) return true;
  if (is_a<realsymbol>(e)) return false;
  if (is_a<function>(e)) {
    const std::string name = ex_to<function>(e).get_name();
    if ((name == "sin" || name == "cos" || name == "tan") && e.nops() == 1) {
      const ex arg = e.op(0).expand();
      const ex k = arg.diff(u);
      if (is_a<numeric>(k) && ex_to<numeric>(k).is_integer() && !k.is_zero() && !(arg - k * u).expand().has(u))
        return true;
    }
  }
  for (size_t i = 0; i < e.nops(); ++i)
    if (!PeriodicIn(e.op(i), u)) return false;
  return e.nops() > 0;
}

}  // namespace

namespace {

// H, the control equations g = dH/du and dg/du, the angle controls, how the controls are found
// (closed form or the inner Newton) and the inner Newton's homotopy term.
void DeriveHamiltonian(Ocp& ocp) {
  const int n = ocp.n(), m = ocp.m();
  // H = f_p + lambda^T b
  auto hamiltonian = [&] {
    ocp.H = ocp.lagrange;
    for (int i = 0; i < n; ++i) ocp.H += ocp.lambda[i] * ocp.b[i];
    ocp.g.assign(m, 0);
    for (int j = 0; j < m; ++j) ocp.g[j] = ocp.H.diff(ocp.u[j]);
    ocp.dg_du = Jacobian(ocp.g, ocp.u);
  };
  hamiltonian();

  // Angle controls (abi.h control_periodic): H is 2 pi-periodic in an unbounded control that
  // enters only through sin, cos, tan of integer multiples of it.
  ocp.u_periodic.assign(m, 0);
  for (int j = 0; j < m; ++j) {
    const bool unbounded = ocp.u_lower[j].is_equal(-ocp.infinity) && ocp.u_upper[j].is_equal(ocp.infinity);
    ocp.u_periodic[j] = unbounded && ocp.H.has(ocp.u[j]) && PeriodicIn(ocp.H, ocp.u[j]) ? 1 : 0;
  }
  if (m == 0) {
    ocp.control_mode = ControlMode::kNone;
  } else {
    ocp.u_closed = ClosedFormControls(ocp);
    ocp.control_mode = ocp.u_closed.empty() ? ControlMode::kNewton : ControlMode::kClosedForm;
  }
  // Controls found by the inner Newton get the homotopy term (method.md section 3, "Starts")
  //   control_regularisation * sum_j R_j,  R_j = (u_j - u_guess_j)^2 / 2, or 1 - cos(u_j - u_guess_j)
  // for an angle (periodic, so the angle stays one): off by default (0). With zero costates H may
  // not depend on a control at all (dg/du = 0, an angle entering only b); the start continues the
  // constant from 1 to 0, so the first problem solves for controls held near their guess.
  if (ocp.control_mode == ControlMode::kNewton &&
      std::find(ocp.constant_names.begin(), ocp.constant_names.end(), kControlRegularisation) == ocp.constant_names.end()) {
    ocp.constant_names.push_back(kControlRegularisation);
    ocp.constant_defaults.push_back(0.0);
    ocp.constant_kinds.push_back(COSTATE_CONSTANT_PENALTY);
    ocp.c.emplace_back(kControlRegularisation);
    ex term = 0;
    for (int j = 0; j < m; ++j) {
      const ex d = ocp.u[j] - ocp.u_guess[j];
      term += ocp.u_periodic[j] ? ex(1 - GiNaC::cos(d)) : ex(d * d / 2);
    }
    term *= ocp.c.back();
    ocp.lagrange += term;
    ocp.penalty += term;
    hamiltonian();
  }

}

// The structure of the implicit form: W, T, M, S_xx, n(y, u) and the Jacobian blocks of the
// midpoint scheme.
void DeriveStructure(Ocp& ocp) {
  const int n = ocp.n();
  const std::vector<realsymbol> y = Concat(ocp.x, ocp.lambda);
  // W_jk = d(A^T lambda)_j / dx_k, T = W^T - W (Jacobian layout, method.md section 2).
  std::vector<ex> At_lambda(n, 0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (!ocp.A(i, j).is_zero()) At_lambda[j] += ocp.A(i, j) * ocp.lambda[i];
  matrix W = Jacobian(At_lambda, ocp.x);
  ocp.W = W;
  // S = lambda^T A(x) v_x, for exact Hessians of a direct transcription (abi.h, eval_S_xx).
  {
    std::vector<ex> grad_S(n, 0);
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        if (!W(j, k).is_zero()) grad_S[k] += ocp.v[j] * W(j, k);
    ocp.S_xx = Jacobian(grad_S, ocp.x);
  }
  ocp.T = matrix(n, n);
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < n; ++k) ocp.T(j, k) = W(k, j) - W(j, k);

  ocp.M = matrix(2 * n, 2 * n);
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < n; ++k) {
      ocp.M(j, k) = ocp.T(j, k);
      ocp.M(j, n + k) = -ocp.A(k, j);
      ocp.M(n + j, k) = ocp.A(j, k);
    }

  ocp.n_vec.assign(2 * n, 0);
  for (int j = 0; j < n; ++j) ocp.n_vec[j] = ocp.H.diff(ocp.x[j]);
  for (int i = 0; i < n; ++i) ocp.n_vec[n + i] = ocp.b[i];

  // d(M(y) v)/dy for the Jacobian blocks of the midpoint scheme (method.md section 3).
  std::vector<ex> Mv(2 * n, 0);
  for (int i = 0; i < 2 * n; ++i)
    for (int k = 0; k < 2 * n; ++k)
      if (!ocp.M(i, k).is_zero()) Mv[i] += ocp.M(i, k) * ocp.v[k];
  ocp.dMv_dy = Jacobian(Mv, y);
  ocp.dn_dy = Jacobian(ocp.n_vec, y);
  ocp.dn_du = Jacobian(ocp.n_vec, ocp.u);
  ocp.dg_dy = Jacobian(ocp.g, y);

}

// The boundary rows and their Jacobians; the eliminated multipliers nu0, nuN and the
// transversality rows, which the sensitivities reuse.
void DeriveBoundary(Ocp& ocp, std::vector<ex>& nu0, std::vector<ex>& nuN, std::vector<ex>& transversality) {
  const int n = ocp.n(), r = ocp.r();
  // Boundary rows with the multipliers eliminated (method.md section 2):
  //   x_i - L_i(rho), x_f - L_f(rho),
  //   L_i'^T (A(x_i)^T lambda_i - grad q_i) - L_f'^T (A(x_f)^T lambda_f + grad q_f).
  exmap at0, atN;
  for (int i = 0; i < n; ++i) {
    at0[ocp.x[i]] = ocp.x0[i];
    at0[ocp.lambda[i]] = ocp.l0[i];
    atN[ocp.x[i]] = ocp.xN[i];
    atN[ocp.lambda[i]] = ocp.lN[i];
  }
  for (size_t k = 0; k < ocp.d.size(); ++k) {
    at0[ocp.d[k]] = ocp.d0[k];
    atN[ocp.d[k]] = ocp.dN[k];
  }
  at0[ocp.z] = ocp.free_final ? 0.0 : ocp.z_initial;
  atN[ocp.z] = ocp.free_final ? GiNaC::ex(1.0) : ocp.ZFinal();
  nu0.assign(n, 0);  // the eliminated multipliers: nu_i and -nu_f
  nuN.assign(n, 0);
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < n; ++i) {
      if (ocp.A(i, k).is_zero()) continue;
      nu0[k] += ocp.A(i, k).subs(at0) * ocp.l0[i];
      nuN[k] += ocp.A(i, k).subs(atN) * ocp.lN[i];
    }
    nu0[k] -= ocp.q_initial.diff(ocp.x0[k]);
    nuN[k] += ocp.q_final.diff(ocp.xN[k]);
  }
  ocp.bc.assign(2 * n + r, 0);
  for (int i = 0; i < n; ++i) {
    ocp.bc[i] = ocp.x0[i] - ocp.L_initial[i];
    ocp.bc[n + i] = ocp.xN[i] - ocp.L_final[i];
  }
  transversality.assign(r, 0);
  for (int j = 0; j < r; ++j) {
    for (int k = 0; k < n; ++k) {
      ex dLi = ocp.L_initial[k].diff(ocp.rho[j]);
      ex dLf = ocp.L_final[k].diff(ocp.rho[j]);
      if (!dLi.is_zero()) transversality[j] += dLi * nu0[k];
      if (!dLf.is_zero()) transversality[j] -= dLf * nuN[k];
    }
    if (ocp.param_switch[j] >= 0) {  // switchable: fixed (switch = 1) or free (switch = 0), same unknowns
      // transversality = -dJ/drho (nu_i = -dJ/dx_i, nu_f = dJ/dx_f), so the row
      //   s (rho - value) - (1 - s) transversality = s (rho - value) + (1 - s) dJ/drho
      // is, for 0 < s < 1, the stationarity of J + s / (2 (1 - s)) (rho - value)^2: a blend of the
      // switch from 1 to 0 follows optima under a quadratic penalty that weakens. With the other sign
      // it would follow stationary points of J - ... (pushing rho away from its value) and stall.
      ex sw = ocp.c[ocp.param_switch[j]];
      ocp.bc[2 * n + j] = sw * (ocp.rho[j] - ocp.param_switch_value[j]) - (1 - sw) * transversality[j];
    } else {
      ocp.bc[2 * n + j] = transversality[j];
    }
  }
  ocp.bc_y0 = Jacobian(ocp.bc, Concat(ocp.x0, ocp.l0));
  ocp.bc_yN = Jacobian(ocp.bc, Concat(ocp.xN, ocp.lN));
  ocp.bc_rho = Jacobian(ocp.bc, ocp.rho);

}

void DeriveSensitivity(Ocp& ocp, const std::vector<ex>& nu0, const std::vector<ex>& nuN, const std::vector<ex>& transversality) {
  const int n = ocp.n(), r = ocp.r();
  // Parameter sensitivity: dJ/dc = integral d/dc (f_p + lambda^T (A x' + b)) dz
  //   + d(q_i + q_f)/dc - nu_i . dL_i/dc - nu_f . dL_f/dc - switch * nu_rho * d(value)/dc.
  ex augmented = ocp.lagrange;
  for (int i = 0; i < n; ++i) {
    ex row = ocp.b[i];
    for (int k = 0; k < n; ++k)
      if (!ocp.A(i, k).is_zero()) row += ocp.A(i, k) * ocp.v[k];
    augmented += ocp.lambda[i] * row;
  }
  ocp.dH_dc.assign(ocp.c.size(), 0);
  ocp.dq_dc.assign(ocp.c.size(), 0);
  for (size_t j = 0; j < ocp.c.size(); ++j) {
    ocp.dH_dc[j] = augmented.diff(ocp.c[j]);
    ex dq = (ocp.q_initial + ocp.q_final).diff(ocp.c[j]);
    for (int k = 0; k < n; ++k) {
      dq -= nu0[k] * ocp.L_initial[k].diff(ocp.c[j]);
      dq += nuN[k] * ocp.L_final[k].diff(ocp.c[j]);
    }
    for (int p = 0; p < r; ++p)
      if (ocp.param_switch[p] >= 0)
        dq -= ocp.c[ocp.param_switch[p]] * transversality[p] * ocp.param_switch_value[p].diff(ocp.c[j]);
    ocp.dq_dc[j] = dq;
  }}

}  // namespace

void DeriveConditions(Ocp& ocp) {
  DeriveHamiltonian(ocp);
  DeriveStructure(ocp);
  std::vector<ex> nu0, nuN, transversality;
  DeriveBoundary(ocp, nu0, nuN, transversality);
  DeriveSensitivity(ocp, nu0, nuN, transversality);
}

}  // namespace costate::symbolic
