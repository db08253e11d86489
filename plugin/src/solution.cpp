#include "costate/solution.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "costate/errors.hpp"
#include "costate/output_file.hpp"
#include "costate/mesh.hpp"
#include "costate/problem.hpp"
#include "csv.hpp"

namespace costate {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool FileExists(const std::string& path) {
  struct stat info {};
  return stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode);
}

// Piecewise linear interpolation of (x, v) at xq (x increasing); constant beyond the ends.
double Interpolate(const std::vector<double>& x, const double* v, int stride, double xq) {
  if (x.size() == 1 || xq <= x.front()) return v[0];
  if (xq >= x.back()) return v[(x.size() - 1) * stride];
  const auto it = std::upper_bound(x.begin(), x.end(), xq);
  const size_t i = static_cast<size_t>(it - x.begin()) - 1;
  const double t = (xq - x[i]) / (x[i + 1] - x[i]);
  return (1.0 - t) * v[i * stride] + t * v[(i + 1) * stride];
}

std::string Join(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

void Solution::ComputeNodeControls() {
  const int m = NumControls(), intervals = Intervals();
  u_nodes.assign(static_cast<size_t>(intervals + 1) * m, kNaN);
  if (m == 0 || intervals < 1 || static_cast<int>(u_midpoints.size()) != intervals * m) return;
  for (int i = 0; i < m; ++i) {
    u_nodes[i] = u_midpoints[i];
    u_nodes[static_cast<size_t>(intervals) * m + i] = u_midpoints[static_cast<size_t>(intervals - 1) * m + i];
  }
  for (int k = 1; k < intervals; ++k) {
    // Linear between the midpoints zbar_{k-1} and zbar_k: weights h_k and h_{k-1}.
    const double h0 = nodes[k] - nodes[k - 1], h1 = nodes[k + 1] - nodes[k];
    const double w0 = h1 / (h0 + h1), w1 = h0 / (h0 + h1);
    for (int i = 0; i < m; ++i)
      u_nodes[static_cast<size_t>(k) * m + i] =
          w0 * u_midpoints[static_cast<size_t>(k - 1) * m + i] + w1 * u_midpoints[static_cast<size_t>(k) * m + i];
  }
}

std::vector<double> Solution::PhysicalNodes() const {
  if (!free_final) return nodes;
  const int n = NumStates();
  std::vector<double> t(nodes.size());
  for (size_t k = 0; k < nodes.size(); ++k) {
    const double z_f = y[k * 2 * n + (n - 1)];
    t[k] = z_initial + nodes[k] * (z_f - z_initial);
  }
  return t;
}

std::string Solution::MidpointPath(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash))
    return path.substr(0, dot) + "_midpoints" + path.substr(dot);
  return path + "_midpoints";
}

void Solution::WriteCsv(const std::string& path, const std::string& midpoint_path) const {
  const int n = NumStates(), m = NumControls(), intervals = Intervals();
  if (intervals < 1 || static_cast<int>(y.size()) != (intervals + 1) * 2 * n)
    throw InputError("cannot write '" + path + "': the solution's y does not match its " + std::to_string(nodes.size()) + " nodes");
  Solution copy;
  const Solution* s = this;
  if (static_cast<int>(u_nodes.size()) != (intervals + 1) * m) {
    copy = *this;
    copy.ComputeNodeControls();
    s = &copy;
  }
  const std::string normalised = independent + "_normalised";
  const std::vector<double> t = PhysicalNodes();
  // Each file complete or not replaced (WriteFileAtomically): the midpoints first, so that a
  // solution.csv is never newer than the midpoints beside it.
  const std::string mid_path = midpoint_path.empty() ? MidpointPath(path) : midpoint_path;
  {
    std::ostringstream out;
    if (free_final) out << normalised << ',';
    out << independent;
    for (const std::string& u : control_names) out << ',' << u;
    out << '\n';
    const bool have_u = static_cast<int>(u_midpoints.size()) == intervals * m;
    for (int k = 0; k < intervals; ++k) {
      const double zbar = 0.5 * (nodes[k] + nodes[k + 1]);
      if (free_final) out << detail::FormatDouble(zbar) << ',';
      out << detail::FormatDouble(0.5 * (t[k] + t[k + 1]));
      for (int i = 0; i < m; ++i) out << ',' << detail::FormatDouble(have_u ? u_midpoints[static_cast<size_t>(k) * m + i] : kNaN);
      out << '\n';
    }
    WriteFileAtomically(mid_path, out.str());
  }
  std::ostringstream out;
  if (free_final) out << normalised << ',';
  out << independent;
  for (const std::string& x : state_names) out << ',' << x;
  for (const std::string& x : state_names) out << ",lambda_" << x;
  for (const std::string& u : control_names) out << ',' << u;
  out << '\n';
  for (int k = 0; k <= intervals; ++k) {
    if (free_final) out << detail::FormatDouble(nodes[k]) << ',';
    out << detail::FormatDouble(t[k]);
    for (int j = 0; j < 2 * n; ++j) out << ',' << detail::FormatDouble(y[static_cast<size_t>(k) * 2 * n + j]);
    for (int i = 0; i < m; ++i) out << ',' << detail::FormatDouble(s->u_nodes[static_cast<size_t>(k) * m + i]);
    out << '\n';
  }
  WriteFileAtomically(path, out.str());
}

Solution Solution::Empty(const Problem& problem, std::vector<double> nodes) {
  Solution s;
  s.model_name = problem.Name();
  s.independent = problem.Independent();
  s.free_final = problem.FreeFinal();
  s.z_initial = problem.ZInitial();
  s.state_names = problem.StateNames();
  s.control_names = problem.ControlNames();
  s.param_names = problem.ParamNames();
  s.nodes = std::move(nodes);
  return s;
}

Solution Solution::ReadCsv(const std::string& path, const Problem& problem, std::vector<std::string>* notes) {
  auto note = [&](const std::string& s) {
    if (notes) notes->push_back(s);
  };
  const detail::CsvFile file = detail::ReadCsvFile(path);
  if (file.header.empty()) throw InputError(path + ": no header line (columns are matched by name)");
  if (file.rows.size() < 2) throw InputError(path + ": at least two rows (nodes) are needed");
  Solution s = Empty(problem);
  const int n = problem.NumStates(), m = problem.NumControls(), rows = static_cast<int>(file.rows.size());
  std::vector<char> used(file.header.size(), 0);
  auto column = [&](const std::string& name) {
    const int c = file.Column(name);
    if (c >= 0) used[c] = 1;
    return c;
  };

  // Nodes in the plugin's z: the normalised column of a free-final problem when present, else
  // the independent variable (normalised by its own range for a free-final problem).
  const std::string normalised = s.independent + "_normalised";
  const int c_norm = column(normalised);
  const int c_ind = column(s.independent);
  if (c_ind < 0 && c_norm < 0) throw InputError(path + ": no column '" + s.independent + "' (the independent variable)");
  s.nodes.resize(rows);
  for (int k = 0; k < rows; ++k) {
    if (s.free_final && c_norm >= 0) {
      s.nodes[k] = file.rows[k][c_norm];
    } else if (s.free_final) {
      const double t0 = file.rows.front()[c_ind], t1 = file.rows.back()[c_ind];
      s.nodes[k] = (file.rows[k][c_ind] - t0) / (t1 - t0);
    } else {
      s.nodes[k] = file.rows[k][c_ind >= 0 ? c_ind : c_norm];
    }
    if (k > 0 && !(s.nodes[k] > s.nodes[k - 1]))
      throw InputError(path + ":" + std::to_string(file.line_numbers[k]) + ": the independent variable does not increase");
  }

  s.y.assign(static_cast<size_t>(rows) * 2 * n, 0.0);
  for (int j = 0; j < 2 * n; ++j) {
    const std::string name = j < n ? problem.StateNames()[j] : problem.CostateNames()[j - n];
    const int c = column(name);
    if (c < 0) {
      if (j < n) throw InputError(path + ": no column for state '" + name + "'");
      note(path + ": no column '" + name + "', the costate starts at 0");
      continue;
    }
    for (int k = 0; k < rows; ++k) s.y[static_cast<size_t>(k) * 2 * n + j] = file.rows[k][c];
  }
  std::vector<double> u_nodes(static_cast<size_t>(rows) * m, kNaN);
  std::vector<char> have_control(m, 0);
  for (int i = 0; i < m; ++i) {
    const int c = column(problem.ControlNames()[i]);
    if (c < 0) continue;
    have_control[i] = 1;
    for (int k = 0; k < rows; ++k) u_nodes[static_cast<size_t>(k) * m + i] = file.rows[k][c];
  }
  std::vector<std::string> ignored;
  for (size_t c = 0; c < file.header.size(); ++c)
    if (!used[c]) ignored.push_back(file.header[c]);
  if (!ignored.empty()) note(path + ": ignored column(s) " + Join(ignored));

  // Midpoint controls: from the midpoint file when it has the rows and the column, else the
  // average of the adjacent node values.
  const int intervals = rows - 1;
  s.u_midpoints.assign(static_cast<size_t>(intervals) * m, kNaN);
  const std::string mid_path = MidpointPath(path);
  detail::CsvFile mid;
  bool have_mid = false;
  if (m > 0 && FileExists(mid_path)) {
    mid = detail::ReadCsvFile(mid_path);
    have_mid = static_cast<int>(mid.rows.size()) == intervals;
    if (!have_mid)
      note(mid_path + ": " + std::to_string(mid.rows.size()) + " rows for " + std::to_string(intervals) +
           " intervals, midpoint controls taken from the nodes instead");
  }
  for (int i = 0; i < m; ++i) {
    const std::string& name = problem.ControlNames()[i];
    const int c = have_mid ? mid.Column(name) : -1;
    if (c >= 0) {
      for (int k = 0; k < intervals; ++k) s.u_midpoints[static_cast<size_t>(k) * m + i] = mid.rows[k][c];
    } else if (have_control[i]) {
      for (int k = 0; k < intervals; ++k)
        s.u_midpoints[static_cast<size_t>(k) * m + i] =
            0.5 * (u_nodes[static_cast<size_t>(k) * m + i] + u_nodes[static_cast<size_t>(k + 1) * m + i]);
    } else {
      note(path + ": no column for control '" + name + "', it starts from the model's guess");
    }
  }
  s.ComputeNodeControls();
  return s;
}

Solution Solution::InterpolateOnto(const Mesh& mesh) const { return InterpolateOnto(mesh.Nodes()); }

Solution Solution::InterpolateOnto(const std::vector<double>& new_nodes) const {
  if (nodes.size() < 2 || new_nodes.size() < 2) throw InputError("interpolating a solution needs at least two nodes");
  const double a = nodes.front(), b = nodes.back();
  const double tol = 1e-9 * std::max({std::fabs(a), std::fabs(b), b - a});
  if (std::fabs(new_nodes.front() - a) > tol || std::fabs(new_nodes.back() - b) > tol) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "the solution covers [%.6g, %.6g] but the new mesh spans [%.6g, %.6g]", a, b,
                  new_nodes.front(), new_nodes.back());
    throw InputError(buffer);
  }
  const int ny = 2 * NumStates(), m = NumControls();
  Solution out = *this;
  out.nodes = new_nodes;
  const size_t nn = new_nodes.size();
  out.y.assign(nn * ny, 0.0);
  for (size_t k = 0; k < nn; ++k)
    for (int j = 0; j < ny; ++j) out.y[k * ny + j] = Interpolate(nodes, y.data() + j, ny, new_nodes[k]);
  const int intervals = Intervals();
  out.u_midpoints.assign((nn - 1) * m, kNaN);
  if (static_cast<int>(u_midpoints.size()) == intervals * m && m > 0) {
    std::vector<double> mid(intervals);
    for (int k = 0; k < intervals; ++k) mid[k] = 0.5 * (nodes[k] + nodes[k + 1]);
    for (size_t k = 0; k + 1 < nn; ++k) {
      const double zq = 0.5 * (new_nodes[k] + new_nodes[k + 1]);
      for (int i = 0; i < m; ++i) out.u_midpoints[k * m + i] = Interpolate(mid, u_midpoints.data() + i, m, zq);
    }
  }
  out.ComputeNodeControls();
  return out;
}

}  // namespace costate
