#include "costate/idas/shooting_verification.hpp"

#include <idas/idas.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "costate/did_you_mean.hpp"
#include "costate/errors.hpp"
#include "costate/plugin_output.hpp"
#include "point_model.hpp"

namespace costate {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string FlagName(int flag) {
  char* name = IDAGetReturnFlagName(flag);
  std::string s = name ? name : ("IDAS flag " + std::to_string(flag));
  std::free(name);
  return s;
}

std::string YName(const Problem& p, int j) {
  return j < p.NumStates() ? p.StateNames()[j] : p.CostateNames()[j - p.NumStates()];
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The IDAS side: one context, vectors, sparse matrix, KLU and integrator memory for all windows.

struct ShootingVerification::Integrator {
  idas_detail::PointModel model;
  SUNContext ctx = nullptr;
  N_Vector yy = nullptr, yp = nullptr;
  SUNMatrix jac = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  bool initialised = false;
  std::string last_eval_error;   // the most recent evaluation failure inside a callback
  std::string last_input_error;  // the most recent non-finite y or y' passed by IDAS (a consequence)
  std::string last_idas_error;  // the most recent message of IDAS' error handler
  int ny = 0;

  Integrator(const Problem& problem, const std::vector<double>& constants, const DataTables* data, const ShootingOptions& o)
      : model(problem, constants, data, idas_detail::ControlSolveOptions{o.control_max_iterations, o.control_tolerance}) {
    ny = model.NumY();
    if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
    yy = N_VNew_Serial(ny, ctx);
    yp = N_VNew_Serial(ny, ctx);
    const SparsePattern& p = model.JacobianPattern();
    jac = SUNSparseMatrix(ny, ny, std::max(p.nnz(), 1), CSC_MAT, ctx);
    if (!yy || !yp || !jac) throw std::runtime_error("SUNDIALS could not allocate the shooting vectors and matrix");
    ls = SUNLinSol_KLU(yy, jac, ctx);
    mem = IDACreate(ctx);
    if (!ls || !mem) throw std::runtime_error("SUNDIALS could not create the KLU solver or the IDAS memory");
    FillPattern(jac);
  }

  ~Integrator() {
    if (mem) IDAFree(&mem);
    if (ls) SUNLinSolFree(ls);
    if (jac) SUNMatDestroy(jac);
    if (yp) N_VDestroy(yp);
    if (yy) N_VDestroy(yy);
    if (ctx) SUNContext_Free(&ctx);
  }

  void FillPattern(SUNMatrix J) const {
    const SparsePattern& p = model.JacobianPattern();
    sunindextype* ptr = SUNSparseMatrix_IndexPointers(J);
    sunindextype* idx = SUNSparseMatrix_IndexValues(J);
    for (int c = 0; c <= ny; ++c) ptr[c] = p.col_ptr[c];
    for (int e = 0; e < p.nnz(); ++e) idx[e] = p.row_index[e];
  }

  static int Residual(realtype t, N_Vector y, N_Vector yp, N_Vector r, void* user) {
    auto* self = static_cast<Integrator*>(user);
    try {
      EvalStatus st = self->model.Residual(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), N_VGetArrayPointer(r));
      if (st.ok()) return 0;
      (st.code == idas_detail::kNonFiniteInput ? self->last_input_error : self->last_eval_error) = st.message;
      return st.code < 0 ? -1 : 1;
    } catch (const std::exception& e) {
      self->last_eval_error = std::string("residual: ") + e.what();
      return -1;
    }
  }

  static int Jacobian(realtype t, realtype cj, N_Vector y, N_Vector yp, N_Vector, SUNMatrix J, void* user, N_Vector,
                      N_Vector, N_Vector) {
    auto* self = static_cast<Integrator*>(user);
    try {
      self->FillPattern(J);  // IDAS zeroes the matrix (SUNMatZero clears the index arrays too)
      EvalStatus st = self->model.Jacobian(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), cj, SUNSparseMatrix_Data(J));
      if (st.ok()) return 0;
      self->last_eval_error = st.message;
      return st.code < 0 ? -1 : 1;
    } catch (const std::exception& e) {
      self->last_eval_error = std::string("Jacobian: ") + e.what();
      return -1;
    }
  }

  static void ErrorHandler(int code, const char* module, const char* function, char* msg, void* user) {
    auto* self = static_cast<Integrator*>(user);
    if (code == IDA_WARNING) return;
    self->last_idas_error = std::string(module ? module : "IDAS") + " " + (function ? function : "") + ": " + (msg ? msg : "");
  }

  // Starts a window at (z0, y0, yp0). Returns an IDAS flag (< 0 on failure).
  int Start(double z0, double z_end, const std::vector<double>& y0, const std::vector<double>& yp0, const ShootingOptions& o) {
    std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(yy));
    std::copy(yp0.begin(), yp0.end(), N_VGetArrayPointer(yp));
    int flag = 0;
    if (!initialised) {
      if ((flag = IDAInit(mem, Residual, z0, yy, yp)) < 0) return flag;
      if ((flag = IDASetUserData(mem, this)) < 0) return flag;
      if ((flag = IDASetErrHandlerFn(mem, ErrorHandler, this)) < 0) return flag;
      if ((flag = IDASetLinearSolver(mem, ls, jac)) < 0) return flag;
      if ((flag = IDASetJacFn(mem, Jacobian)) < 0) return flag;
      initialised = true;
    } else if ((flag = IDAReInit(mem, z0, yy, yp)) < 0) {
      return flag;
    }
    if ((flag = IDASStolerances(mem, o.rtol, o.atol)) < 0) return flag;
    if ((flag = IDASetMaxNumSteps(mem, o.max_steps)) < 0) return flag;
    return IDASetStopTime(mem, z_end);
  }
};

// ---------------------------------------------------------------------------------------------

namespace {

// The solution's midpoint control at z by name: linear between midpoints, constant beyond.
std::vector<double> ControlHint(const Solution& s, const Problem& problem, double z) {
  const int m = problem.NumControls(), intervals = s.Intervals(), ms = s.NumControls();
  std::vector<double> u(m, kNaN);
  if (intervals < 1 || static_cast<int>(s.u_midpoints.size()) != intervals * ms) return u;
  std::vector<double> mid(intervals);
  for (int k = 0; k < intervals; ++k) mid[k] = 0.5 * (s.nodes[k] + s.nodes[k + 1]);
  int k = static_cast<int>(std::upper_bound(mid.begin(), mid.end(), z) - mid.begin()) - 1;  // mid[k] <= z
  for (int i = 0; i < m; ++i) {
    const auto it = std::find(s.control_names.begin(), s.control_names.end(), problem.ControlNames()[i]);
    if (it == s.control_names.end()) continue;
    const int c = static_cast<int>(it - s.control_names.begin());
    auto at = [&](int q) { return s.u_midpoints[static_cast<size_t>(q) * ms + c]; };
    if (k < 0) u[i] = at(0);
    else if (k >= intervals - 1) u[i] = at(intervals - 1);
    else {
      const double w = (z - mid[k]) / (mid[k + 1] - mid[k]);
      u[i] = (1 - w) * at(k) + w * at(k + 1);
    }
  }
  return u;
}

}  // namespace

// InputError unless the solution is one of this model on its domain, with the controls frozen
// controls need.
void ShootingVerification::CheckSolution(const Solution& solution) const {
  const int n = problem_.NumStates(), ny = 2 * n;
  if (solution.state_names != problem_.StateNames())
    throw InputError("the solution's states do not match model '" + problem_.Name() + "'");
  const int intervals = solution.Intervals();
  if (intervals < 1) throw InputError("the solution needs at least two nodes");
  if (static_cast<int>(solution.y.size()) != (intervals + 1) * ny)
    throw InputError("the solution has " + std::to_string(solution.y.size()) + " values of y for " +
                     std::to_string(intervals + 1) + " nodes of " + std::to_string(ny) + " components");
  for (int k = 0; k < intervals; ++k)
    if (!(solution.nodes[k + 1] > solution.nodes[k]))
      throw InputError("the solution's nodes do not increase at node " + std::to_string(k + 1));
  const double begin = problem_.MeshBegin(), end = problem_.MeshEnd(constants_);
  const double tol = 1e-9 * std::max({1.0, std::fabs(begin), std::fabs(end)});
  if (std::fabs(solution.nodes.front() - begin) > tol || std::fabs(solution.nodes.back() - end) > tol)
    throw InputError("the solution spans [" + ShortNumber(solution.nodes.front()) + ", " + ShortNumber(solution.nodes.back()) +
                     "] but model '" + problem_.Name() + "' is posed on [" + ShortNumber(begin) + ", " + ShortNumber(end) + "]" +
                     (problem_.FreeFinal() ? " (free final value: the normalised domain)" : ""));

  if (options_.frozen_controls) {
    const int m = problem_.NumControls();
    for (int i = 0; i < m; ++i) {
      const std::string& name = problem_.ControlNames()[i];
      const auto it = std::find(solution.control_names.begin(), solution.control_names.end(), name);
      const int c = static_cast<int>(it - solution.control_names.begin());
      bool given = it != solution.control_names.end() &&
                   static_cast<int>(solution.u_midpoints.size()) == intervals * solution.NumControls();
      for (int k = 0; given && k < intervals; ++k)
        given = std::isfinite(solution.u_midpoints[static_cast<size_t>(k) * solution.NumControls() + c]);
      if (!given) throw InputError("frozen controls need the solution's midpoint values of control '" + name + "' on every interval");
    }
  }
}

// Integrates window [k0, k0 + window] from node k0's y and measures the scaled defect at each node
// against the solution; *sum_sq and *count collect the squares for the RMS.
ShootingWindow ShootingVerification::IntegrateWindow(Integrator& in, const Solution& solution, int k0, int index, double* sum_sq,
                                                     long* count) const {
  const int ny = 2 * problem_.NumStates(), intervals = solution.Intervals(), m = options_.window;
  std::vector<double> y0(ny), yp0(ny);
  ShootingWindow w;
  w.index = index;
  w.first_node = k0;
  w.last_node = std::min(k0 + m, intervals);
  w.z_begin = solution.nodes[w.first_node];
  w.z_end = solution.nodes[w.last_node];
  const std::string label = "window " + std::to_string(w.index) + " (nodes " + std::to_string(w.first_node) + "-" +
                            std::to_string(w.last_node) + ", " + in.model.PointLabel(w.z_begin) + " .. " +
                            ShortNumber(w.z_end) + ")";
  in.last_eval_error.clear();
  in.last_input_error.clear();
  in.last_idas_error.clear();
  std::copy(solution.y.begin() + static_cast<size_t>(k0) * ny, solution.y.begin() + static_cast<size_t>(k0 + 1) * ny, y0.begin());
  const std::vector<double> hint = ControlHint(solution, problem_, w.z_begin);
  in.model.SetControlHint(hint.data());
  in.model.SetControlWarmStart(hint.data());
  w.failed_at = w.z_begin;
  // frozen_controls: interval k's midpoint controls (ControlHint at the midpoint is exactly them).
  auto freeze = [&](int k) {
    if (!options_.frozen_controls) return;
    const std::vector<double> u = ControlHint(solution, problem_, 0.5 * (solution.nodes[k] + solution.nodes[k + 1]));
    in.model.SetFrozenControls(u.data());
  };
  auto consistent_start = [&](double z, const std::vector<double>& y, std::vector<double>* yp) {
    EvalStatus status;
    try {
      status = in.model.ConsistentDerivative(z, y.data(), yp->data());
    } catch (const std::exception& e) {
      status.code = -1;
      status.message = e.what();
    }
    return status;
  };
  freeze(k0);
  EvalStatus st = consistent_start(w.z_begin, y0, &yp0);
  if (!st.ok()) {
    w.flag = "EVALUATION";
    w.message = label + ": cannot start: " + st.message;
  } else {
    int flag = in.Start(w.z_begin, w.z_end, y0, yp0, options_);
    if (flag < 0) {
      w.flag = FlagName(flag);
      w.message = label + ": IDAS setup failed with " + w.flag + (in.last_idas_error.empty() ? "" : ": " + in.last_idas_error);
    }
    double sq = 0.0;
    int values = 0;
    long steps = 0, residual_evaluations = 0, jacobian_evaluations = 0;
    auto collect_counters = [&]() {  // IDAReInit resets them
      long v = 0;
      if (IDAGetNumSteps(in.mem, &v) == IDA_SUCCESS) steps += v;
      if (IDAGetNumResEvals(in.mem, &v) == IDA_SUCCESS) residual_evaluations += v;
      if (IDAGetNumJacEvals(in.mem, &v) == IDA_SUCCESS) jacobian_evaluations += v;
    };
    for (int j = w.first_node + 1; flag >= 0 && j <= w.last_node; ++j) {
      in.model.SetControlHint(ControlHint(solution, problem_, solution.nodes[j]).data());
      if (options_.frozen_controls && j > w.first_node + 1) {
        // The frozen controls jump at the node: restart IDAS there from the integrated y.
        collect_counters();
        freeze(j - 1);
        const double* current = N_VGetArrayPointer(in.yy);
        std::vector<double> y_node(current, current + ny), yp_node(ny);
        const EvalStatus restart = consistent_start(solution.nodes[j - 1], y_node, &yp_node);
        if (!restart.ok()) {
          w.flag = "EVALUATION";
          w.message = label + ": cannot restart at node " + std::to_string(j - 1) + ": " + restart.message;
          flag = -1;
          break;
        }
        if ((flag = in.Start(solution.nodes[j - 1], w.z_end, y_node, yp_node, options_)) < 0) {
          w.flag = FlagName(flag);
          w.message = label + ": IDAS restart failed with " + w.flag;
          break;
        }
      }
      realtype tret = w.z_begin;
      flag = IDASolve(in.mem, solution.nodes[j], &tret, in.yy, in.yp, IDA_NORMAL);
      if (flag < 0) {
        realtype tcur = tret;
        IDAGetCurrentTime(in.mem, &tcur);
        w.failed_at = tcur;
        w.flag = FlagName(flag);
        w.message = label + ": IDAS failed with " + w.flag + " at " + in.model.PointLabel(tcur) +
                    (in.last_idas_error.empty() ? "" : " (" + in.last_idas_error + ")") +
                    (!in.last_eval_error.empty()    ? "; last evaluation failure: " + in.last_eval_error
                     : !in.last_input_error.empty() ? "; " + in.last_input_error
                                                    : std::string());
        break;
      }
      const double* ys = N_VGetArrayPointer(in.yy);
      const double* yc = solution.y.data() + static_cast<size_t>(j) * ny;
      double node_max = 0.0;
      for (int c = 0; c < ny; ++c) {
        const double d = std::fabs(ys[c] - yc[c]) / std::max(1.0, std::fabs(yc[c]));
        if (!std::isfinite(d)) {
          w.flag = "NONFINITE";
          w.message = label + ": the integrated " + YName(problem_, c) + " is not finite at node " + std::to_string(j);
          flag = -1;
          break;
        }
        sq += d * d;
        ++values;
        node_max = std::max(node_max, d);
        if (d > w.max_defect || w.worst_component < 0) {
          w.max_defect = std::max(w.max_defect, d);
          w.worst_node = j;
          w.worst_component = c;
        }
      }
      if (flag < 0) break;
      ++w.compared_nodes;
      w.failed_at = solution.nodes[j];
      if (j == w.last_node) w.end_defect = node_max;
    }
    collect_counters();
    w.steps = steps;
    w.residual_evaluations = residual_evaluations;
    w.jacobian_evaluations = jacobian_evaluations;
    if (flag >= 0) {
      w.ok = true;
      w.flag = "IDA_SUCCESS";
      w.rms_defect = values > 0 ? std::sqrt(sq / values) : 0.0;
      *sum_sq += sq;
      *count += values;
      if (w.worst_component >= 0) w.worst_name = YName(problem_, w.worst_component);
    }
  }
  return w;
}

ShootingReport ShootingVerification::Run(const Solution& solution) {
  CheckSolution(solution);
  ShootingReport report;
  report.options = options_;
  report.threshold = options_.threshold;
  Integrator in(problem_, constants_, &data_, options_);
  double sum_sq = 0.0;
  long count = 0;
  for (int k0 = 0; k0 < solution.Intervals(); k0 += options_.window) {
    ShootingWindow w = IntegrateWindow(in, solution, k0, static_cast<int>(report.windows.size()), &sum_sq, &count);
    if (w.ok) {
      if (report.worst_window < 0 || w.max_defect > report.max_defect) {
        report.max_defect = w.max_defect;
        report.worst_window = w.index;
      }
    } else {
      ++report.failed_windows;
      if (report.message.empty()) report.message = w.message;
    }
    report.windows.push_back(std::move(w));
  }
  report.boundary_residual = BoundaryResidual(solution, &report.boundary_worst);
  report.ok = report.failed_windows == 0;
  report.rms_defect = count > 0 ? std::sqrt(sum_sq / count) : 0.0;
  if (report.ok) {
    const ShootingWindow& worst = report.windows[report.worst_window];
    report.message = std::string(report.Passed() ? "passed" : "FAILED") + ": max scaled defect " + ShortNumber(report.max_defect, 3) +
                     (report.Passed() ? " < " : " >= ") + ShortNumber(report.threshold, 3) + " (window " +
                     std::to_string(worst.index) + ", " + worst.worst_name + " at node " + std::to_string(worst.worst_node) +
                     "), RMS " + ShortNumber(report.rms_defect, 3) + " over " + std::to_string(report.windows.size()) + " windows";
  } else {
    report.message = std::to_string(report.failed_windows) + " of " + std::to_string(report.windows.size()) +
                     " windows failed; first: " + report.message;
  }
  return report;
}

double ShootingVerification::BoundaryResidual(const Solution& solution, std::string* worst) const {
  const int ny = problem_.NumY(), r = problem_.NumParams(), nd = problem_.NumData();
  worst->clear();
  std::vector<double> d0(nd), dN(nd), dd(nd), out(problem_.NumBoundaryRows(), 0.0);
  for (int j = 0; j < nd; ++j) {
    const DataTable& t = data_.at(problem_.DataNames()[j]);
    t.Evaluate(solution.nodes.front(), &d0[j], &dd[j]);
    t.Evaluate(solution.nodes.back(), &dN[j], &dd[j]);
  }
  costate_boundary_point bp{};
  bp.y0 = solution.y.data();
  bp.yN = solution.y.data() + static_cast<size_t>(solution.Intervals()) * ny;
  bp.c = constants_.data();
  bp.d0 = d0.data();
  bp.dN = dN.data();
  // Without rho (a solution read from CSV alone), guessed from the ends as the Discretisation does.
  std::vector<double> rho = solution.rho;
  const bool guessed = static_cast<int>(rho.size()) != r;
  if (guessed) {
    rho.assign(r, 0.0);
    const int rc = r > 0 ? problem_.Model().eval_param_guess(&bp, rho.data()) : 0;
    if (rc != 0) {
      *worst = "rho unknown (eval_param_guess failed with code " + std::to_string(rc) + ")";
      return kNaN;
    }
  }
  bp.rho = rho.data();
  const int rc = problem_.Model().eval_bc(&bp, out.data());
  if (rc != 0) {
    *worst = "eval_bc failed with code " + std::to_string(rc);
    return kNaN;
  }
  double max = 0.0;
  for (int i = 0; i < problem_.NumBoundaryRows(); ++i) {
    const double a = std::fabs(out[i]);
    if (!(a <= max)) {  // also NaN
      max = a;
      *worst = problem_.BoundaryNames()[i];
      if (!std::isfinite(a)) break;
    }
  }
  if (guessed && r > 0) *worst += std::string(worst->empty() ? "" : ", ") + "rho guessed from the ends";
  return max;
}

// ---------------------------------------------------------------------------------------------

bool ShootingAvailable(std::string* reason) {
  if (reason) reason->clear();
  return true;
}

}  // namespace costate
