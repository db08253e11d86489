// Reading a model file (YAML, docs/model-format.md) into the symbolic Ocp.
//
// Expressions are parsed by GiNaC's parser in strict mode against a symbol table that grows as the
// file is read: constants, the independent variable, states, controls, data functions, then each
// definition in order (a definition is inlined where it is used). Calls that GiNaC does not know are
// registered GiNaC functions (der, data functions, the regularised functions) that are expanded
// right after parsing, so every error can still name the YAML node it came from.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <optional>
#include <set>
#include <sstream>

#include "costate/abi.h"
#include "costate/symbolic/ocp.hpp"
#include "symbolic_util.hpp"

namespace costate::symbolic {

using GiNaC::ex;
using GiNaC::exmap;
using GiNaC::numeric;

namespace {

// The GiNaC functions the parser understands beyond GiNaC's own, registered once per process.
// GiNaC 1.8's parser treats a prototype table value as an encoded function serial (serial * 2 + 1),
// not as a C++ reader function: see parse_context.h. We use that documented encoding.
unsigned RegisteredFunction(const std::string& name, unsigned nargs) {
  static std::map<std::pair<std::string, unsigned>, unsigned> serials;
  auto key = std::make_pair(name, nargs);
  auto it = serials.find(key);
  if (it != serials.end()) return it->second;
  unsigned serial = GiNaC::function::register_new(GiNaC::function_options(name, nargs));
  serials[key] = serial;
  return serial;
}

GiNaC::reader_func EncodeSerial(unsigned serial) {
  std::uintptr_t u = (static_cast<std::uintptr_t>(serial) << 1) | 1u;
  return reinterpret_cast<GiNaC::reader_func>(reinterpret_cast<void*>(u));
}

struct RegularisedFunction {
  const char* name;
  unsigned nargs;
};
constexpr RegularisedFunction kRegularised[] = {
    {"rabs", 2}, {"rsign", 2}, {"rpos", 2}, {"rmax", 3}, {"rmin", 3}};

const std::set<std::string>& ReservedNames() {
  static const std::set<std::string> names = {
      "Pi", "pi", "I", "Euler", "Catalan", "der", "sin", "cos", "tan", "exp", "log", "sqrt",
      "abs", "atan", "atan2", "asin", "acos", "sinh", "cosh", "tanh", "pow", "power", "rabs",
      "rsign", "rpos", "rmax", "rmin", "step", "csgn", "min", "max", "free", "lambda"};
  return names;
}

const char* const kTopLevelKeys[] = {
    "name", "description", "independent", "domain", "constants", "data", "states", "controls",
    "definitions", "dynamics", "cost", "boundary", "controls_bounds", "constraints", "guess",
    "mesh", "continuation", "lagrangian"};

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& message) const {
    if (node.IsDefined() && node.Mark().line >= 0)
      throw ModelError(file_, node.Mark().line + 1, node.Mark().column + 1, message);
    throw ModelError(file_, 0, 0, message);
  }

  YAML::Node Load() {
    const std::string text = ReadFileOrThrow(file_);
    CheckModelText(file_, text);
    try {
      root_ = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      throw ModelError(file_, e.mark.line + 1, e.mark.column + 1, "YAML syntax error: " + e.msg);
    }
    if (!root_.IsMap()) Fail(root_, "a model file must be a YAML mapping of sections (name:, states:, ...)");
    std::map<std::string, int> seen;  // yaml-cpp keeps duplicate keys: a second section would be ignored
    for (auto it = root_.begin(); it != root_.end(); ++it) {
      std::string key = it->first.as<std::string>();
      auto first = seen.find(key);
      if (first != seen.end())
        Fail(it->first, "duplicate section '" + key + "' (first on line " + std::to_string(first->second) + ")");
      seen[key] = it->first.Mark().line + 1;
      bool known = std::find(std::begin(kTopLevelKeys), std::end(kTopLevelKeys), key) !=
                   std::end(kTopLevelKeys);
      if (!known)
        Fail(it->first, "unknown section '" + key + "'" +
                            DidYouMean(key, std::vector<std::string>(std::begin(kTopLevelKeys),
                                                                     std::end(kTopLevelKeys))));
    }
    return root_;
  }

  YAML::Node Required(const YAML::Node& map, const std::string& key, const YAML::Node& where) const {
    YAML::Node n = map[key];
    if (!n) Fail(where, "missing section '" + key + "'");
    return n;
  }

  std::string Scalar(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) Fail(n, what + " must be a single value");
    return n.Scalar();
  }

  double Number(const YAML::Node& n, const std::string& what) const {
    std::string s = Scalar(n, what);
    char* end = nullptr;
    double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0' || !std::isfinite(v))
      Fail(n, what + " must be a number, got '" + s + "'");
    return v;
  }

  // Checks an identifier and that it is not taken yet.
  void Declare(const YAML::Node& n, const std::string& name, const std::string& kind) {
    static const std::string first = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ_";
    static const std::string rest = first + "0123456789";
    if (name.empty() || first.find(name[0]) == std::string::npos ||
        name.find_first_not_of(rest) != std::string::npos)
      Fail(n, "'" + name + "' is not a valid name for a " + kind + " (letters, digits, _)");
    if (ReservedNames().count(name)) Fail(n, "'" + name + "' is reserved and cannot name a " + kind);
    if (name.rfind("lambda_", 0) == 0)
      Fail(n, "'" + name + "': names starting with 'lambda_' are reserved for costates");
    auto it = declared_.find(name);
    if (it != declared_.end())
      Fail(n, "duplicate name '" + name + "': already declared as " +
                  (std::string("aeiou").find(it->second.first[0]) != std::string::npos ? "an " : "a ") + it->second.first +
                  " on line " + std::to_string(it->second.second));
    declared_[name] = {kind, n.Mark().line + 1};
  }

  std::vector<std::string> DeclaredNames() const {
    std::vector<std::string> names;
    for (const auto& kv : declared_) names.push_back(kv.first);
    return names;
  }

  std::string file_;
  YAML::Node root_;
  std::map<std::string, std::pair<std::string, int>> declared_;
};

// Expands the registered functions of a freshly parsed expression.
class Expander {
 public:
  Expander(const Reader& reader, Ocp& ocp, const std::map<std::string, int>& data_index)
      : reader_(reader), ocp_(ocp), data_index_(data_index) {}

  ex Expand(const ex& e, const YAML::Node& node, const std::string& what) {
    node_ = &node;
    what_ = &what;
    return Walk(e);
  }

  // The total derivative der(e) of an already expanded expression (the chain rule of Walk).
  ex Der(const ex& e, const YAML::Node& node, const std::string& what) {
    node_ = &node;
    what_ = &what;
    return TotalDerivative(e);
  }

  GiNaC::realsymbol z_original;  // the independent variable as written
  bool data_allowed = true;      // false while parsing boundary values

 private:
  ex Walk(const ex& e) {
    if (GiNaC::is_a<GiNaC::function>(e)) {
      const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
      if (name == "der") return TotalDerivative(Walk(e.op(0)));
      auto data = data_index_.find(name);
      if (data != data_index_.end()) {
        if (!data_allowed)
          reader_.Fail(*node_, "data function '" + name + "' cannot be used in " + *what_ +
                                   " (boundary values see constants and boundary parameters only)");
        ex arg = Walk(e.op(0));
        if (!arg.is_equal(z_original))
          reader_.Fail(*node_, "data function '" + name + "' must be called with the independent variable, as " +
                                   name + "(" + ocp_.independent + "), in " + *what_);
        return ocp_.d[data->second];
      }
      if (name == "rabs" || name == "rsign" || name == "rpos" || name == "rmax" || name == "rmin") {
        std::vector<ex> a;
        for (size_t i = 0; i < e.nops(); ++i) a.push_back(Walk(e.op(i)));
        return Regularised(name, a);
      }
      if (name == "abs" || name == "csgn" || name == "step")
        reader_.Fail(*node_, "'" + name + "' is not differentiable; use the regularised r" +
                                 (name == "abs" ? std::string("abs") : std::string("sign")) +
                                 "(x, h) in " + *what_);
    }
    if (e.nops() == 0) return e;
    GiNaC::exvector ops;
    bool changed = false;
    for (size_t i = 0; i < e.nops(); ++i) {
      ops.push_back(Walk(e.op(i)));
      if (!ops.back().is_equal(e.op(i))) changed = true;
    }
    if (!changed) return e;
    return RebuildWith(e, ops);
  }

  static ex RebuildWith(const ex& e, const GiNaC::exvector& ops) {
    // map() rebuilds any container with new operands; feed it the replacement operands in order.
    struct Replace : GiNaC::map_function {
      const GiNaC::exvector& ops;
      size_t next = 0;
      explicit Replace(const GiNaC::exvector& o) : ops(o) {}
      ex operator()(const ex&) override { return ops[next++]; }
    } replace(ops);
    return e.map(replace);
  }

  // der(e) = sum_i de/dx_i der(x_i) + de/dz + sum_k de/dd_k d_k'(z)  (the chain rule).
  ex TotalDerivative(const ex& arg) {
    for (int j = 0; j < ocp_.m(); ++j)
      if (arg.has(ocp_.u[j]))
        reader_.Fail(*node_, "der() of an expression containing the control '" + ocp_.control_names[j] +
                                 "' in " + *what_ + ": the dynamics must be linear in the derivatives");
    for (int i = 0; i < ocp_.n(); ++i)
      if (arg.has(ocp_.xdot[i]))
        reader_.Fail(*node_, "nested der() in " + *what_ + ": second derivatives are not allowed; "
                                 "introduce a state for the rate");
    ex result = arg.diff(z_original);
    for (int i = 0; i < ocp_.n(); ++i)
      if (arg.has(ocp_.x[i])) result += arg.diff(ocp_.x[i]) * ocp_.xdot[i];
    for (size_t k = 0; k < ocp_.d.size(); ++k)
      if (arg.has(ocp_.d[k])) result += arg.diff(ocp_.d[k]) * ocp_.dd[k];
    return result;
  }

  // Smooth stand-ins for non-differentiable functions (method.md section 5).
  static ex Regularised(const std::string& name, const std::vector<ex>& a) {
    if (name == "rabs") return GiNaC::sqrt(a[0] * a[0] + a[1] * a[1]);
    if (name == "rsign") return a[0] / GiNaC::sqrt(a[0] * a[0] + a[1] * a[1]);
    if (name == "rpos") return (a[0] + GiNaC::sqrt(a[0] * a[0] + a[1] * a[1])) / 2;
    ex diff = a[0] - a[1];
    ex root = GiNaC::sqrt(diff * diff + a[2] * a[2]);
    if (name == "rmax") return (a[0] + a[1] + root) / 2;
    return (a[0] + a[1] - root) / 2;  // rmin
  }

  const Reader& reader_;
  Ocp& ocp_;
  const std::map<std::string, int>& data_index_;
  const YAML::Node* node_ = nullptr;
  const std::string* what_ = nullptr;
};

// The penalty families (method.md section 5). Each returns P; `xi` maps [a, b] to [-1, 1].
ex CosLogBarrier(const ex& u, const ex& a, const ex& b, const ex& eps, const ex& tol) {
  ex xi = (2 * u - (a + b)) / (b - a);
  ex scale = -eps / GiNaC::log(GiNaC::sin(GiNaC::Pi * tol / 2));  // P(b - delta) = epsilon
  return -scale * GiNaC::log(GiNaC::cos(GiNaC::Pi * xi / 2));
}
// u solving P'(u) = r in closed form: xi = (2/pi) atan(r (b - a) / (scale pi)).
ex CosLogInverse(const ex& r, const ex& a, const ex& b, const ex& eps, const ex& tol) {
  ex scale = -eps / GiNaC::log(GiNaC::sin(GiNaC::Pi * tol / 2));
  ex xi = 2 / GiNaC::Pi * GiNaC::atan(r * (b - a) / (scale * GiNaC::Pi));
  return (a + b) / 2 + (b - a) / 2 * xi;
}
ex QuadraticPenalty(const ex& u, const ex& a, const ex& b, const ex& eps, const ex& tol) {
  ex xi = (2 * u - (a + b)) / (b - a);
  return eps * GiNaC::pow(xi / (1 - tol), 2);
}
ex QuadraticInverse(const ex& r, const ex& a, const ex& b, const ex& eps, const ex& tol) {
  // P'(u) = 4 eps xi / ((1 - tol)^2 (b - a)) = r.
  ex xi = r * GiNaC::pow(1 - tol, 2) * (b - a) / (4 * eps);
  return (a + b) / 2 + (b - a) / 2 * xi;
}
// Path constraint g <= 0. Exterior: epsilon at g = tolerance, a positive part smoothed over a bend
// `smooth` wide in units of the tolerance (1/20 by default).
ex ExteriorPenalty(const ex& gval, const ex& eps, const ex& tol, const ex& smooth) {
  ex s = gval / tol;
  ex pos = (s + GiNaC::sqrt(s * s + smooth * smooth)) / 2;
  return eps * pos * pos;
}
// Interior: zero at g = -tolerance, infinite at g = 0; undefined (recoverable error) beyond.
ex LogBarrier(const ex& gval, const ex& eps, const ex& tol) { return -eps * GiNaC::log(-gval / tol); }

using ConstantAdder = std::function<GiNaC::realsymbol(const YAML::Node&, const std::string&, double, int)>;
using ExpressionParser = std::function<ex(const YAML::Node&, const std::string&)>;

// Lagrange's equations d/dt(dT/dqdot) - dT/dq + dV/dq = Q + constraint forces, in the implicit form
// A(x) x' + b = 0: the mass matrix is never inverted. Each holonomic constraint Phi(q) = 0
// is kept by the penalty formulation of method.md section 1,
//   Phi_q^T alpha (Phi'' + 2 xi w Phi' + w^2 Phi),
// and every time derivative is the chain rule with q' = qdot substituted (kinematics q' = qdot).
void LagrangeEquations(const Reader& reader, Ocp& ocp, const YAML::Node& lag, const GiNaC::symtab& table,
                       const std::vector<std::pair<int, int>>& mechanical, const ConstantAdder& add_constant,
                       const ExpressionParser& parse, Expander& expander, std::vector<ex>& residuals,
                       std::vector<YAML::Node>& nodes, std::vector<std::string>& names, std::vector<ex>& holonomic) {
  auto free_of_controls = [&](const ex& e, const YAML::Node& node, const std::string& what) {
    for (int j = 0; j < ocp.m(); ++j)
      if (e.has(ocp.u[j]))
        reader.Fail(node, what + " depends on the control '" + ocp.control_names[j] +
                              "': energies and constraints may depend on the coordinates and rates only");
    for (const auto& s : ocp.xdot)
      if (e.has(s)) reader.Fail(node, what + " cannot contain der()");
  };
  if (!lag["kinetic"]) reader.Fail(lag, "'lagrangian' needs kinetic: (the kinetic energy T(q, qdot))");
  ex T = parse(lag["kinetic"], "the kinetic energy");
  free_of_controls(T, lag["kinetic"], "the kinetic energy");
  ex V = 0;
  if (lag["potential"]) {
    V = parse(lag["potential"], "the potential energy");
    free_of_controls(V, lag["potential"], "the potential energy");
  }
  std::vector<ex> Q(mechanical.size(), 0);
  if (YAML::Node forces = lag["forces"]) {
    if (!forces.IsMap()) reader.Fail(forces, "'forces' must be a mapping coordinate: generalised force");
    for (auto it = forces.begin(); it != forces.end(); ++it) {
      std::string name = it->first.as<std::string>();
      size_t k = 0;
      while (k < mechanical.size() && ocp.state_names[mechanical[k].first] != name) ++k;
      if (k == mechanical.size()) {
        std::vector<std::string> coordinates;
        for (const auto& [q, v] : mechanical) coordinates.push_back(ocp.state_names[q]);
        reader.Fail(it->first, "'" + name + "' in 'forces' is not a generalised coordinate" + DidYouMean(name, coordinates));
      }
      Q[k] = parse(it->second, "the generalised force of '" + name + "'");
      for (const auto& s : ocp.xdot)
        if (Q[k].has(s)) reader.Fail(it->second, "the generalised force of '" + name + "' cannot contain der()");
    }
  }
  exmap rates;  // q' -> qdot
  for (const auto& [q, v] : mechanical) rates[ocp.xdot[q]] = ocp.x[v];
  // Penalty constants: the `penalty:` expressions, else the model's constants alpha, xi, w, else new ones.
  ex alpha, xi, w;
  std::vector<ex> constraint_terms;
  if (YAML::Node cs = lag["constraints"]) {
    if (!cs.IsSequence()) reader.Fail(cs, "'constraints' must be a list of expressions Phi(q) (meaning Phi = 0)");
    YAML::Node pen = lag["penalty"];
    auto constant = [&](const char* key, double value) -> ex {
      if (pen && pen[key]) return parse(pen[key], std::string("the penalty constant ") + key);
      auto it = table.find(key);
      if (it != table.end() && GiNaC::is_a<GiNaC::symbol>(it->second)) return it->second;
      return add_constant(cs, key, value, COSTATE_CONSTANT_PENALTY);
    };
    alpha = constant("alpha", 1e3);
    xi = constant("xi", 1.0);
    w = constant("w", 10.0);
    for (size_t c = 0; c < cs.size(); ++c) {
      const std::string what = "holonomic constraint " + std::to_string(c + 1);
      ex phi = parse(cs[c], what);
      free_of_controls(phi, cs[c], what);
      bool has_coordinate = false;
      for (const auto& [q, v] : mechanical) has_coordinate = has_coordinate || phi.has(ocp.x[q]);
      if (!has_coordinate) reader.Fail(cs[c], what + " contains no generalised coordinate");
      for (const auto& [q, v] : mechanical)
        if (phi.has(ocp.x[v])) reader.Fail(cs[c], what + " depends on the rate '" + ocp.state_names[v] + "': holonomic constraints are Phi(q) = 0");
      ex dphi = expander.Der(phi, cs[c], what).subs(rates);
      ex ddphi = expander.Der(dphi, cs[c], what).subs(rates);
      constraint_terms.push_back(phi);
      constraint_terms.push_back(alpha * (ddphi + 2 * xi * w * dphi + w * w * phi));
      holonomic.push_back(phi);
    }
  }
  for (const auto& [q, v] : mechanical) {
    residuals.push_back(ocp.xdot[q] - ocp.x[v]);
    nodes.push_back(lag["coordinates"]);
    names.push_back("kinematics " + ocp.state_names[q]);
  }
  for (size_t k = 0; k < mechanical.size(); ++k) {
    const auto [q, v] = mechanical[k];
    const std::string what = "the Lagrange equation of '" + ocp.state_names[q] + "'";
    ex momentum = T.diff(ocp.x[v]);
    ex r = expander.Der(momentum, lag["kinetic"], what).subs(rates) - T.diff(ocp.x[q]) + V.diff(ocp.x[q]) - Q[k];
    for (size_t c = 0; c < constraint_terms.size(); c += 2)
      r += constraint_terms[c].diff(ocp.x[q]) * constraint_terms[c + 1];
    residuals.push_back(r);
    nodes.push_back(lag["kinetic"]);
    names.push_back("lagrange " + ocp.state_names[q]);
  }
}

// `coordinates:` of `lagrangian:` or of `independent:`: a list of names (rates NAME_dot) or a mapping
// coordinate: rate. Each with the node that named it.
std::vector<std::pair<YAML::Node, std::pair<std::string, std::string>>> CoordinatesAndRates(const Reader& reader,
                                                                                           const YAML::Node& qs) {
  std::vector<std::pair<YAML::Node, std::pair<std::string, std::string>>> pairs;
  if (qs.IsSequence())
    for (const auto& q : qs) pairs.push_back({q, {reader.Scalar(q, "a coordinate"), reader.Scalar(q, "a coordinate") + "_dot"}});
  else if (qs.IsMap())
    for (auto it = qs.begin(); it != qs.end(); ++it)
      pairs.push_back({it->first, {it->first.as<std::string>(), reader.Scalar(it->second, "the rate of a coordinate")}});
  else
    reader.Fail(qs, "'coordinates' must be a list of names or a mapping coordinate: rate");
  return pairs;
}

// A number to six significant digits (for messages).
std::string Shortest(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

using TableParser = std::function<ex(const GiNaC::symtab&, const YAML::Node&, const std::string&)>;

// The independent (minimal) coordinates of a constrained `lagrangian:` section (docs/model-format.md,
// "Independent coordinates"): theta with rates omega and the positions q = Q(theta) of every
// generalised coordinate on the constraint manifold. The boundary conditions and the guess may name
// them; the generator maps them to the dependent coordinates (method.md section 1).
struct Independent {
  std::vector<std::string> names, rate_names;
  std::vector<GiNaC::realsymbol> theta, omega;
  std::vector<ex> position;                 // per generalised coordinate: Q_k(theta)
  std::vector<std::pair<int, int>> mechanical;  // (coordinate, rate) state indices
  std::vector<ex> holonomic;                // Phi_c(q)

  bool Present() const { return !names.empty(); }
  // The index of a coordinate (is_rate false) or rate (true) called `name`, or -1.
  int IndexOf(const std::string& name, bool* is_rate) const {
    for (size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) return *is_rate = false, static_cast<int>(i);
      if (rate_names[i] == name) return *is_rate = true, static_cast<int>(i);
    }
    return -1;
  }
  // The state of the mechanism at theta, omega, moved off the manifold by mu_c along grad Phi_c (the
  // positions) and by nu_c along grad Phi_c (the rates):
  //   q = Q(theta) + sum_c mu_c grad Phi_c(Q(theta)),   v = Q_theta(theta) omega + sum_c nu_c grad Phi_c(Q(theta)).
  // [Q_theta, grad Phi^T] spans the coordinates (tangent and normal spaces), so theta, omega, mu, nu
  // parametrise every state near the manifold; Phi and Phi' move with mu and nu only.
  void Map(const Ocp& ocp, const std::vector<ex>& th, const std::vector<ex>& om, const std::vector<ex>& mu,
           const std::vector<ex>& nu, std::vector<ex>& L) const {
    GiNaC::exmap at_theta, on_manifold;
    for (size_t i = 0; i < theta.size(); ++i) at_theta[theta[i]] = th[i];
    for (size_t k = 0; k < mechanical.size(); ++k) on_manifold[ocp.x[mechanical[k].first]] = position[k].subs(at_theta);
    for (size_t k = 0; k < mechanical.size(); ++k) {
      const auto [q, v] = mechanical[k];
      ex pos = position[k].subs(at_theta), rate = 0;
      for (size_t i = 0; i < theta.size(); ++i) rate += position[k].diff(theta[i]).subs(at_theta) * om[i];
      for (size_t c = 0; c < holonomic.size(); ++c) {
        const ex gradient = holonomic[c].diff(ocp.x[q]).subs(on_manifold);
        pos += mu[c] * gradient;
        rate += nu[c] * gradient;
      }
      L[q] = pos;
      L[v] = rate;
    }
  }
};

Independent ReadIndependent(Reader& reader, const Ocp& ocp, const YAML::Node& lag,
                            const std::vector<std::pair<int, int>>& mechanical, const std::vector<ex>& holonomic,
                            const TableParser& parse_with) {
  Independent ind;
  ind.mechanical = mechanical;
  ind.holonomic = holonomic;
  YAML::Node node = lag["independent"];
  if (!node) return ind;
  if (!node.IsMap() || !node["coordinates"] || !node["positions"])
    reader.Fail(node, "'independent' needs coordinates: (a list of names, or a mapping coordinate: rate) and positions: (generalised coordinate: its expression in them)");
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    if (key != "coordinates" && key != "positions")
      reader.Fail(it->first, "unknown key '" + key + "' in 'independent'" + DidYouMean(key, {"coordinates", "positions"}));
  }
  if (holonomic.empty())
    reader.Fail(node, "'independent' coordinates need 'constraints:' in 'lagrangian' (without constraints the generalised coordinates are independent already)");
  YAML::Node qs = node["coordinates"];
  for (auto& [n, qv] : CoordinatesAndRates(reader, qs)) {
    reader.Declare(n, qv.first, "independent coordinate");
    reader.Declare(n, qv.second, "independent rate");
    ind.names.push_back(qv.first);
    ind.rate_names.push_back(qv.second);
    ind.theta.emplace_back(qv.first);
    ind.omega.emplace_back(qv.second);
  }
  const size_t dof = mechanical.size() - holonomic.size();
  if (ind.names.size() != dof)
    reader.Fail(qs, "'independent' has " + std::to_string(ind.names.size()) + " coordinate(s), but " +
                        std::to_string(mechanical.size()) + " generalised coordinates under " + std::to_string(holonomic.size()) +
                        " constraint(s) have " + std::to_string(dof) + " degree(s) of freedom");
  GiNaC::symtab table;
  for (size_t k = 0; k < ocp.c.size(); ++k) table[ocp.constant_names[k]] = ocp.c[k];
  table["pi"] = GiNaC::Pi;
  table["Pi"] = GiNaC::Pi;
  for (size_t i = 0; i < ind.theta.size(); ++i) table[ind.names[i]] = ind.theta[i];
  YAML::Node positions = node["positions"];
  if (!positions.IsMap()) reader.Fail(positions, "'positions' must be a mapping generalised coordinate: expression in the independent coordinates");
  ind.position.assign(mechanical.size(), ex());
  std::vector<bool> given(mechanical.size(), false);
  for (auto it = positions.begin(); it != positions.end(); ++it) {
    const std::string name = it->first.as<std::string>();
    std::vector<std::string> coordinates;
    size_t k = 0;
    for (const auto& [q, v] : mechanical) coordinates.push_back(ocp.state_names[q]);
    while (k < coordinates.size() && coordinates[k] != name) ++k;
    if (k == coordinates.size())
      reader.Fail(it->first, "'" + name + "' in 'positions' is not a generalised coordinate" + DidYouMean(name, coordinates));
    if (given[k]) reader.Fail(it->first, "'" + name + "' is given twice in 'positions'");
    given[k] = true;
    ind.position[k] = parse_with(table, it->second, "the position of '" + name + "'");
  }
  for (size_t k = 0; k < mechanical.size(); ++k)
    if (!given[k])
      reader.Fail(positions, "'positions' gives no expression for the generalised coordinate '" + ocp.state_names[mechanical[k].first] + "'");
  // The positions must lie on the constraints: Phi_c(Q(theta)) = 0 at sample angles, constants at their defaults.
  GiNaC::exmap numbers;
  for (size_t k = 0; k < ocp.c.size(); ++k) numbers[ocp.c[k]] = ocp.constant_defaults[k];
  for (int sample = 0; sample < 3; ++sample) {
    GiNaC::exmap at;
    std::string where;
    for (size_t i = 0; i < ind.theta.size(); ++i) {
      const double value = 0.37 + 0.61 * static_cast<double>(i) + 0.83 * sample;
      at[ind.theta[i]] = value;
      where += (i ? ", " : "") + ind.names[i] + " = " + Shortest(value);
    }
    GiNaC::exmap q_at;
    double size = 1;
    for (size_t k = 0; k < mechanical.size(); ++k) {
      const ex value = ind.position[k].subs(at).subs(numbers).evalf();
      q_at[ocp.x[mechanical[k].first]] = value;
      if (GiNaC::is_a<numeric>(value)) size = std::max(size, std::fabs(GiNaC::ex_to<numeric>(value).to_double()));
    }
    for (size_t c = 0; c < holonomic.size(); ++c) {
      const ex phi = holonomic[c].subs(q_at).subs(numbers).evalf();
      const double value = GiNaC::is_a<numeric>(phi) ? GiNaC::ex_to<numeric>(phi).to_double() : NAN;
      if (!(std::fabs(value) <= 1e-9 * size * size))
        reader.Fail(positions, "the positions do not satisfy holonomic constraint " + std::to_string(c + 1) + ": it is " +
                                   Shortest(value) + " at " + where +
                                   " (constants at their defaults), not 0");
    }
  }
  return ind;
}

// A penalty-stabilised constraint moves by a damped motion of its own, Phi'' + 2 xi w Phi' + w^2 Phi =
// O(1/alpha), that no control steers: its value and its rate are fixed by one end. Boundary
// conditions that fix either of them at both ends over-determine the problem and make the Newton
// matrix singular (a chain whose final conditions set every velocity). Refused here
// with the rows at fault and the fix.
void CheckConstraintModes(const Reader& reader, const Ocp& ocp, const Independent& ind, const YAML::Node& lag,
                          const YAML::Node& bnode) {
  GiNaC::exmap at_initial, at_final;
  for (int i = 0; i < ocp.n(); ++i) {
    at_initial[ocp.x[i]] = ocp.L_initial[i];
    at_final[ocp.x[i]] = ocp.L_final[i];
  }
  auto fixed = [&](const ex& e, const GiNaC::exmap& end) {
    const ex value = e.subs(end);
    for (const auto& r : ocp.rho)
      if (value.has(r)) return false;
    return true;
  };
  for (size_t c = 0; c < ind.holonomic.size(); ++c) {
    const ex phi = ind.holonomic[c];
    ex rate = 0;
    for (const auto& [q, v] : ind.mechanical) rate += phi.diff(ocp.x[q]) * ocp.x[v];
    for (const auto& [mode, what] : {std::make_pair(phi, "value"), std::make_pair(rate, "rate")}) {
      if (!fixed(mode, at_initial) || !fixed(mode, at_final)) continue;
      reader.Fail(bnode && bnode["final"] ? bnode["final"] : (bnode ? bnode : lag),
                  std::string("the boundary conditions fix the ") + what + " of holonomic constraint " + std::to_string(c + 1) +
                      " ('" + lag["constraints"][c].Scalar() +
                      "') at both ends: the penalty formulation keeps a constraint by a motion of its own that no control "
                      "steers, so one end determines it and the other over-determines the problem (the Newton matrix is "
                      "singular). Give that end in independent coordinates ('independent:' in 'lagrangian', "
                      "docs/model-format.md), or map it with free offsets along the constraint as "
                      "examples/pendulum_natural.yaml does");
    }
  }
}

}  // namespace

namespace {

// Reads a model file section by section into an Ocp (ParseModel). The sections share the symbol
// tables, the states' layout and what the boundary section decides for the guess, so they are the
// methods of one parser object.
class ModelParser {
 public:
  explicit ModelParser(const std::string& path) : path(path), reader(path) {}

  Ocp Parse() {
    ReadHeader();
    ReadDataFunctions();
    ReadStatesAndControls();
    ReadDefinitions();
    ReadDynamics();
    ReadCost();
    ReadControlBounds();
    ReadPathConstraints();
    ReadBoundary();
    ReadGuess();
    Rescale();
    CheckContinuation();
    return std::move(ocp);
  }

 private:
  void ReadHeader();
  void ReadDataFunctions();
  void ReadStatesAndControls();
  void ReadDefinitions();
  void ReadDynamics();
  void ReadCost();
  void ReadControlBounds();
  void ReadPathConstraints();
  void ReadBoundary();
  void ReadGuess();
  void Rescale();
  void CheckContinuation();

  GiNaC::realsymbol AddConstant(const YAML::Node& node, const std::string& name, double value, int kind);
  ex ParseWith(const GiNaC::symtab& syms, const YAML::Node& node, const std::string& what);
  ex Parse(const YAML::Node& node, const std::string& what) { return ParseWith(table, node, what); }
  static int DependsOnAny(const ex& e, const std::vector<GiNaC::realsymbol>& syms);
  ex AtEnd(const ex& q, const std::vector<GiNaC::realsymbol>& at, const std::vector<GiNaC::realsymbol>& data_at, const ex& z_end);
  ex Endpoint(const char* key, const std::vector<GiNaC::realsymbol>& at, const std::vector<GiNaC::realsymbol>& data_at, const ex& z_end);
  int StateIndex(const YAML::Node& node, const std::string& name, const std::string& where);
  GiNaC::realsymbol ImplicitParam(const std::string& name);
  void MapIndependentEnd(const std::string& key, const YAML::Node& end, const std::vector<std::optional<YAML::Node>>& given_theta, const std::vector<std::optional<YAML::Node>>& given_omega, std::vector<ex>& L, std::vector<ex>& fixed, std::vector<bool>& has_fixed, std::vector<bool>& nodes);
  std::vector<bool> ReadEnd(const char* key, std::vector<ex>& L, std::vector<ex>& fixed, std::vector<bool>& has_fixed);
  ex StraightLine(bool fi, const ex& initial, bool ff, const ex& final_value);
  void ReadGuessEntries(const char* key, const std::vector<std::string>& names, std::vector<ex>& out);
  // Adapters for the section readers outside the class (LagrangeEquations, ReadIndependent).
  const ConstantAdder constant_adder = [this](const YAML::Node& node, const std::string& name, double value, int kind) {
    return AddConstant(node, name, value, kind);
  };
  const ExpressionParser parser = [this](const YAML::Node& node, const std::string& what) { return Parse(node, what); };
  const TableParser table_parser = [this](const GiNaC::symtab& syms, const YAML::Node& node, const std::string& what) {
    return ParseWith(syms, node, what);
  };

  struct ControlPenalty { int control; std::string family; ex a, b, eps, tol, P; };
  struct EndGuess {
    int param;
    int coordinate;  // index into independent.names
    bool rate;
    bool at_final;
  };

  const std::string path;
  Reader reader;
  Ocp ocp;
  YAML::Node root, domain, lagrangian, cost, bnode, guess;
  GiNaC::symtab table;           // every symbol of the model's expressions
  GiNaC::symtab boundary_table;  // constants and boundary parameters only
  GiNaC::symtab guess_table;     // constants and the independent variable
  GiNaC::prototype_table functions;
  std::optional<Expander> expander;
  std::string free_name;  // of a free final value
  std::map<std::string, int> data_index;
  std::vector<std::pair<int, int>> mechanical;  // (coordinate, rate) state indices of `lagrangian:`
  int n = 0;       // states, the free final value included
  int n_user = 0;  // states of the model file
  std::vector<ex> holonomic;  // the constraints Phi_c(q) of `lagrangian:`
  Independent independent;
  ex lagrange = 0, penalty = 0;
  ex state_penalty = 0;  // the path constraints' penalties that involve no control (constraints_at_ends)
  ex ends_length = 0;
  std::vector<ControlPenalty> control_penalties;
  // The boundary section's parameters and fixed values, for the guess.
  int r_named = 0;
  std::vector<ex> param_guess_named;
  std::vector<bool> cyclic;
  // Maps free of rho, for the default guess; an ex() is 0, so which states have one is kept apart
  // (a state fixed at 0 once counted as not fixed, and its guess lost the straight line).
  std::vector<ex> fixed_initial, fixed_final;
  std::vector<bool> has_fixed_initial, has_fixed_final;
  std::vector<EndGuess> independent_guesses;
  // The independent coordinates' values fixed at [initial, final] (for the default guess); which are
  // fixed is kept apart, as for the states, since an ex() is 0.
  std::vector<std::vector<ex>> independent_fixed;
  std::vector<std::vector<bool>> independent_has_fixed;
};

GiNaC::realsymbol ModelParser::AddConstant(const YAML::Node& node, const std::string& name, double value, int kind) {
  reader.Declare(node, name, kind == COSTATE_CONSTANT_USER ? "constant" : "generated constant");
  ocp.constant_names.push_back(name);
  ocp.constant_defaults.push_back(value);
  ocp.constant_kinds.push_back(kind);
  ocp.c.emplace_back(name);
  table[name] = ocp.c.back();
  return ocp.c.back();
}

ex ModelParser::ParseWith(const GiNaC::symtab& syms, const YAML::Node& node, const std::string& what) {
  if (!node.IsScalar()) reader.Fail(node, what + " must be an expression");
  std::string text = node.Scalar();
  if (text.find_first_not_of(" \t\n") == std::string::npos) reader.Fail(node, what + " is empty");
  for (const char* f : {"max", "min"}) {  // GiNaC's parser gives a misleading message for these
    for (size_t pos = text.find(f); pos != std::string::npos; pos = text.find(f, pos + 1)) {
      bool starts = pos == 0 || !(std::isalnum(static_cast<unsigned char>(text[pos - 1])) || text[pos - 1] == '_');
      size_t after = text.find_first_not_of(" \t", pos + 3);
      if (starts && after != std::string::npos && text[after] == '(')
        reader.Fail(node, std::string("'") + f + "' is not differentiable; use the regularised r" + f + "(a, b, h) in " + what);
    }
  }
  expander->data_allowed = syms.count(ocp.independent) > 0;
  ex e;
  try {
    GiNaC::parser p(syms, true, functions);
    e = p(text);
  } catch (const GiNaC::parse_error& err) {
    const std::string msg = err.what();
    for (const char* f : {"max", "min"})
      if (msg.find(std::string("no function \"") + f + "\"") != std::string::npos)
        reader.Fail(node, std::string("'") + f + "' is not differentiable; use the regularised r" + f + "(a, b, h) in " + what);
    reader.Fail(node, "cannot parse " + what + ": " + CleanGinacMessage(msg));
  } catch (const std::invalid_argument& err) {
    std::string msg = err.what();
    auto q1 = msg.find('"'), q2 = msg.rfind('"');
    if (msg.find("not found") != std::string::npos && q1 != std::string::npos && q2 > q1) {
      std::string sym = msg.substr(q1 + 1, q2 - q1 - 1);
      std::vector<std::string> known;
      for (const auto& kv : syms) known.push_back(kv.first);
      reader.Fail(node, "unknown symbol '" + sym + "' in " + what + DidYouMean(sym, known));
    }
    reader.Fail(node, "cannot parse " + what + ": " + CleanGinacMessage(msg));
  } catch (const std::exception& err) {
    reader.Fail(node, "cannot parse " + what + ": " + CleanGinacMessage(err.what()));
  }
  ex expanded = expander->Expand(e, node, what);
  for (auto it = expanded.preorder_begin(); it != expanded.preorder_end(); ++it)
    if (GiNaC::is_a<numeric>(*it) && !GiNaC::ex_to<numeric>(*it).is_real())
      reader.Fail(node, what + " is complex (sqrt or log of a negative number?)");
  return expanded;
}

int ModelParser::DependsOnAny(const ex& e, const std::vector<GiNaC::realsymbol>& syms) {
  for (size_t i = 0; i < syms.size(); ++i)
    if (e.has(syms[i])) return static_cast<int>(i);
  return -1;
}

ex ModelParser::AtEnd(const ex& q, const std::vector<GiNaC::realsymbol>& at, const std::vector<GiNaC::realsymbol>& data_at, const ex& z_end) {
  exmap to_end;
  for (int i = 0; i < n; ++i) to_end[ocp.x[i]] = at[i];
  for (size_t k = 0; k < ocp.d.size(); ++k) to_end[ocp.d[k]] = data_at[k];
  to_end[expander->z_original] = z_end;
  return q.subs(to_end);
}

ex ModelParser::Endpoint(const char* key, const std::vector<GiNaC::realsymbol>& at, const std::vector<GiNaC::realsymbol>& data_at, const ex& z_end) {
  ex ends = ends_length.is_zero() ? ex(0) : ends_length * AtEnd(state_penalty, at, data_at, z_end);
  if (!cost[key]) return ends;
  ex q = Parse(cost[key], std::string("the ") + key + " cost");
  int j = DependsOnAny(q, ocp.u);
  if (j >= 0) reader.Fail(cost[key], std::string("the ") + key + " cost depends on the control '" + ocp.control_names[j] + "'");
  if (DependsOnAny(q, ocp.xdot) >= 0) reader.Fail(cost[key], std::string("the ") + key + " cost cannot contain der()");
  return AtEnd(q, at, data_at, z_end) + ends;
}

int ModelParser::StateIndex(const YAML::Node& node, const std::string& name, const std::string& where) {
  auto pos = std::find(ocp.state_names.begin(), ocp.state_names.end(), name);
  if (pos == ocp.state_names.end())
    reader.Fail(node, "'" + name + "' in " + where + " is not a state" + DidYouMean(name, ocp.state_names));
  return static_cast<int>(pos - ocp.state_names.begin());
}

GiNaC::realsymbol ModelParser::ImplicitParam(const std::string& name) {
  ocp.param_names.push_back(name);
  ocp.rho.emplace_back(name);
  ocp.param_switch.push_back(-1);
  ocp.param_switch_value.push_back(0);
  return ocp.rho.back();
}

void ModelParser::MapIndependentEnd(const std::string& key, const YAML::Node& end, const std::vector<std::optional<YAML::Node>>& given_theta, const std::vector<std::optional<YAML::Node>>& given_omega, std::vector<ex>& L, std::vector<ex>& fixed, std::vector<bool>& has_fixed, std::vector<bool>& nodes) {
  const bool at_final = key == "final";
  for (const auto& [q, v] : mechanical)
    if (nodes[q] || nodes[v] || cyclic[q] || cyclic[v])
      reader.Fail(end, "the " + key + " end gives the independent coordinates and also the generalised " +
                           (nodes[q] || cyclic[q] ? "coordinate '" + ocp.state_names[q] : "rate '" + ocp.state_names[v]) +
                           "'" + (cyclic[q] || cyclic[v] ? " (cyclic)" : "") + ": give the mechanism's state one way");
  const size_t d = independent.names.size(), nc = holonomic.size();
  std::vector<ex> th(d), om(d), mu(nc, 0), nu(nc, 0);
  for (size_t j = 0; j < d; ++j)
    for (const bool rate : {false, true}) {
      const std::optional<YAML::Node>& value = rate ? given_omega[j] : given_theta[j];
      const std::string& name = rate ? independent.rate_names[j] : independent.names[j];
      ex& out = rate ? om[j] : th[j];
      if (value) {
        out = ParseWith(boundary_table, *value, "the " + key + " value of '" + name + "'");
        if (!rate && DependsOnAny(out, ocp.rho) < 0) {
          independent_fixed[at_final][j] = out;
          independent_has_fixed[at_final][j] = true;
        }
      } else {
        out = ImplicitParam(name + "_" + key);
        independent_guesses.push_back({ocp.r() - 1, static_cast<int>(j), rate, at_final});
      }
    }
  for (size_t c = 0; at_final && c < nc; ++c) {
    mu[c] = ImplicitParam("constraint" + std::to_string(c + 1) + "_final");
    nu[c] = ImplicitParam("constraint" + std::to_string(c + 1) + "_rate_final");
  }
  independent.Map(ocp, th, om, mu, nu, L);
  for (const auto& [q, v] : mechanical)
    for (const int i : {q, v}) {
      nodes[i] = true;
      if (DependsOnAny(L[i], ocp.rho) < 0) {
        fixed[i] = L[i];
        has_fixed[i] = true;
      }
    }
}

std::vector<bool> ModelParser::ReadEnd(const char* key, std::vector<ex>& L, std::vector<ex>& fixed, std::vector<bool>& has_fixed) {
  std::vector<bool> nodes(n, false);  // which states this end gives
  if (!bnode || !bnode[key]) return nodes;
  YAML::Node end = bnode[key];
  if (!end.IsMap()) reader.Fail(end, std::string("'") + key + "' must be a mapping state: value");
  std::vector<std::optional<YAML::Node>> given_theta(independent.names.size()), given_omega(independent.names.size());
  bool any_independent = false;
  for (auto it = end.begin(); it != end.end(); ++it) {
    std::string name = it->first.as<std::string>();
    bool is_rate = false;
    if (const int j = independent.IndexOf(name, &is_rate); j >= 0) {
      if (it->second.IsMap()) reader.Fail(it->second, "an independent coordinate or rate takes a value (an expression), not a switchable condition");
      std::optional<YAML::Node>& slot = is_rate ? given_omega[j] : given_theta[j];
      if (slot) reader.Fail(it->first, "'" + name + "' is given twice at the " + key + " end");
      slot.emplace(it->second);
      any_independent = true;
      continue;
    }
    int i = StateIndex(it->first, name, std::string("'") + key + "'");
    if (cyclic[i]) reader.Fail(it->first, "state '" + name + "' is cyclic and cannot also be given at the " + key + " end");
    if (nodes[i]) reader.Fail(it->first, "state '" + name + "' is given twice at the " + key + " end");
    nodes[i] = true;
    YAML::Node value = it->second;
    if (value.IsMap()) {  // switchable: {value: expr, switch: NAME, default: fixed|free}
      if (!value["value"] || !value["switch"])
        reader.Fail(value, "a switchable condition is written {value: EXPR, switch: NAME, default: fixed|free}");
      std::string sw = reader.Scalar(value["switch"], "switch");
      std::string def = value["default"] ? reader.Scalar(value["default"], "default") : "fixed";
      if (def != "fixed" && def != "free") reader.Fail(value["default"], "the default of a switch is 'fixed' or 'free'");
      ex target = ParseWith(boundary_table, value["value"], "the " + std::string(key) + " value of '" + name + "'");
      AddConstant(value["switch"], sw, def == "fixed" ? 1.0 : 0.0, COSTATE_CONSTANT_SWITCH);
      boundary_table[sw] = ocp.c.back();
      L[i] = ImplicitParam(name + "_" + key);
      ocp.param_switch.back() = static_cast<int>(ocp.c.size()) - 1;
      ocp.param_switch_value.back() = target;
      fixed[i] = target;
      has_fixed[i] = true;
    } else {
      L[i] = ParseWith(boundary_table, value, "the " + std::string(key) + " value of '" + name + "'");
      if (DependsOnAny(L[i], ocp.rho) < 0) {
        fixed[i] = L[i];
        has_fixed[i] = true;
      }
    }
  }
  if (any_independent) MapIndependentEnd(key, end, given_theta, given_omega, L, fixed, has_fixed, nodes);
  return nodes;
}

ex ModelParser::StraightLine(bool fi, const ex& initial, bool ff, const ex& final_value) {
  const ex frac = (expander->z_original - ocp.z_initial) / (ocp.ZFinal() - ocp.z_initial);
  if (fi && ff) return initial + (final_value - initial) * frac;
  return fi ? initial : ff ? final_value : ex(0);
}

void ModelParser::ReadGuessEntries(const char* key, const std::vector<std::string>& names, std::vector<ex>& out) {
  if (!guess || !guess[key]) return;
  YAML::Node g = guess[key];
  if (!g.IsMap()) reader.Fail(g, std::string("'guess: ") + key + "' must be a mapping name: expression");
  for (auto it = g.begin(); it != g.end(); ++it) {
    std::string name = it->first.as<std::string>();
    bool is_rate = false;
    if (std::string(key) == "states" && independent.IndexOf(name, &is_rate) >= 0) continue;  // IndependentGuess
    auto pos = std::find(names.begin(), names.end(), name);
    if (pos == names.end())
      reader.Fail(it->first, "'" + name + "' in 'guess: " + key + "' is not one of the " + key + DidYouMean(name, names));
    out[pos - names.begin()] = ParseWith(guess_table, it->second, std::string("the guess of '") + name + "'");
  }
}

// The name, the independent variable, the constants and the domain.
void ModelParser::ReadHeader() {
  ocp.file = path;
  ocp.z = GiNaC::realsymbol("z");
  ocp.hash = ModelHash(path);
  root = reader.Load();

  ocp.name = reader.Scalar(reader.Required(root, "name", root), "name");
  {
    static const std::string ok = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_";
    if (ocp.name.empty() || ocp.name.find_first_not_of(ok) != std::string::npos || std::isdigit(ocp.name[0]))
      reader.Fail(root["name"], "the model name '" + ocp.name + "' must be an identifier (letters, digits, _)");
  }
  ocp.independent = root["independent"] ? reader.Scalar(root["independent"], "independent") : "t";
  reader.Declare(root["independent"] ? root["independent"] : root, ocp.independent, "independent variable");

  table["pi"] = GiNaC::Pi;
  table["Pi"] = GiNaC::Pi;

  // ---- constants (run-time inputs of the plugin) ----
  if (YAML::Node cs = root["constants"]) {
    if (!cs.IsMap()) reader.Fail(cs, "'constants' must be a mapping name: value");
    for (auto it = cs.begin(); it != cs.end(); ++it) {
      std::string name = it->first.as<std::string>();
      AddConstant(it->first, name, reader.Number(it->second, "constant '" + name + "'"), COSTATE_CONSTANT_USER);
    }
  }

  // ---- domain ----
  domain = reader.Required(root, "domain", root);
  if (!domain.IsSequence() || domain.size() != 2) reader.Fail(domain, "'domain' must be [initial, final]");
  ocp.z_initial = reader.Number(domain[0], "the initial value of the domain");
  if (domain[1].IsMap()) {
    YAML::Node f = domain[1];
    if (!f["free"]) reader.Fail(f, "a free final value is written {free: NAME, guess: VALUE}");
    free_name = reader.Scalar(f["free"], "free");
    if (!f["guess"]) reader.Fail(f, "the free final value '" + free_name + "' needs a guess: {free: " + free_name + ", guess: VALUE}");
    ocp.z_final = reader.Number(f["guess"], "guess");
    ocp.free_final = true;
  } else if (auto named = std::find(ocp.constant_names.begin(), ocp.constant_names.end(),
                                     domain[1].IsScalar() ? domain[1].Scalar() : std::string());
             named != ocp.constant_names.end()) {
    // `domain: [0, L]`: the end is a run-time constant (a road's length: costate solve --set L=...).
    ocp.domain_constant = static_cast<int>(named - ocp.constant_names.begin());
    ocp.z_final = ocp.constant_defaults[ocp.domain_constant];
  } else {
    if (domain[1].IsScalar() && !domain[1].Scalar().empty() &&
        (std::isalpha(static_cast<unsigned char>(domain[1].Scalar()[0])) || domain[1].Scalar()[0] == '_'))
      reader.Fail(domain[1], "the final value of the domain '" + domain[1].Scalar() +
                                 "' is neither a number nor a constant declared under 'constants:'");
    ocp.z_final = reader.Number(domain[1], "the final value of the domain");
  }
  if (!(ocp.z_final > ocp.z_initial)) reader.Fail(domain, "the domain must have final > initial");
}

// The data functions (tables given at run time).
void ModelParser::ReadDataFunctions() {
  // ---- data functions ----
  if (YAML::Node ds = root["data"]) {
    std::vector<std::pair<YAML::Node, std::string>> names;
    if (ds.IsSequence())
      for (const auto& n : ds) names.push_back({n, reader.Scalar(n, "a data function name")});
    else if (ds.IsMap())
      for (auto it = ds.begin(); it != ds.end(); ++it) names.push_back({it->first, it->first.as<std::string>()});
    else
      reader.Fail(ds, "'data' must be a list of names or a mapping name: {file:, interpolation:}");
    for (auto& [node, name] : names) {
      reader.Declare(node, name, "data function");
      if (ocp.free_final) reader.Fail(node, "data function '" + name + "' needs a fixed domain, but the final value is free");
      data_index[name] = static_cast<int>(ocp.data_names.size());
      ocp.data_names.push_back(name);
      ocp.d.emplace_back(name);
      ocp.dd.emplace_back("d_" + name);
      ocp.d0.emplace_back(name + "_0");
      ocp.dN.emplace_back(name + "_N");
    }
  }
}

// The states (and the coordinates and rates of `lagrangian:`), the controls, their symbols and the parser's functions.
void ModelParser::ReadStatesAndControls() {
  // ---- states and controls ----
  auto read_names = [&](const YAML::Node& list, const std::string& kind) {
    std::vector<std::pair<YAML::Node, std::string>> out;
    if (!list.IsSequence()) reader.Fail(list, "'" + kind + "s' must be a list of names");
    for (const auto& n : list) out.push_back({n, reader.Scalar(n, "a " + kind + " name")});
    return out;
  };
  lagrangian = root["lagrangian"];
  YAML::Node states_node = lagrangian && !root["states"] ? root : reader.Required(root, "states", root);
  if (root["states"])
    for (auto& [node, name] : read_names(states_node, "state")) {
      reader.Declare(node, name, "state");
      ocp.state_names.push_back(name);
    }
  // Generalised coordinates of a `lagrangian:` section, each with its rate as a state (q' = qdot).
  if (lagrangian) {
    if (!lagrangian.IsMap() || !lagrangian["coordinates"])
      reader.Fail(lagrangian, "'lagrangian' needs coordinates: (a list of names, or a mapping coordinate: rate), kinetic:, and optionally potential:, forces:, constraints:, penalty:, independent:");
    for (auto it = lagrangian.begin(); it != lagrangian.end(); ++it) {
      std::string key = it->first.as<std::string>();
      const std::vector<std::string> keys = {"coordinates", "kinetic", "potential", "forces", "constraints", "penalty", "independent"};
      if (std::find(keys.begin(), keys.end(), key) == keys.end())
        reader.Fail(it->first, "unknown key '" + key + "' in 'lagrangian'" + DidYouMean(key, keys));
    }
    const auto pairs = CoordinatesAndRates(reader, lagrangian["coordinates"]);
    auto state_or_new = [&](const YAML::Node& node, const std::string& name, const std::string& kind) {
      auto pos = std::find(ocp.state_names.begin(), ocp.state_names.end(), name);
      if (pos != ocp.state_names.end()) return static_cast<int>(pos - ocp.state_names.begin());
      reader.Declare(node, name, kind);
      ocp.state_names.push_back(name);
      return static_cast<int>(ocp.state_names.size()) - 1;
    };
    for (auto& [node, qv] : pairs) {
      int q = state_or_new(node, qv.first, "generalised coordinate");
      int v = state_or_new(node, qv.second, "generalised rate");
      for (const auto& [q2, v2] : mechanical)
        if (q2 == q || v2 == v || q2 == v || v2 == q)
          reader.Fail(node, "state '" + ocp.state_names[q] + "' or '" + ocp.state_names[v] + "' appears twice in 'coordinates'");
      mechanical.push_back({q, v});
    }
  }
  if (ocp.state_names.empty()) reader.Fail(states_node, "a model needs at least one state");
  if (ocp.free_final) {
    reader.Declare(domain[1]["free"], free_name, "free final value");
    ocp.state_names.push_back(free_name);
  }
  if (YAML::Node cn = root["controls"])
    for (auto& [node, name] : read_names(cn, "control")) {
      reader.Declare(node, name, "control");
      ocp.control_names.push_back(name);
    }
  n = static_cast<int>(ocp.state_names.size());
  for (const auto& s : ocp.state_names) {
    ocp.x.emplace_back(s);
    ocp.lambda.emplace_back("lambda_" + s);
    ocp.xdot.emplace_back("der_" + s);
    ocp.x0.emplace_back(s + "_0");
    ocp.l0.emplace_back("lambda_" + s + "_0");
    ocp.xN.emplace_back(s + "_N");
    ocp.lN.emplace_back("lambda_" + s + "_N");
    ocp.v.emplace_back("v_" + s);
  }
  for (const auto& s : ocp.state_names) ocp.v.emplace_back("v_lambda_" + s);
  for (const auto& s : ocp.control_names) ocp.u.emplace_back(s);

  expander.emplace(reader, ocp, data_index);
  expander->z_original = GiNaC::realsymbol(ocp.independent);
  table[ocp.independent] = expander->z_original;
  for (int i = 0; i < n; ++i) table[ocp.state_names[i]] = ocp.x[i];
  for (int j = 0; j < ocp.m(); ++j) table[ocp.control_names[j]] = ocp.u[j];

  functions = GiNaC::get_default_reader();
  functions[GiNaC::prototype("der", 1)] = EncodeSerial(RegisteredFunction("der", 1));
  for (const auto& f : kRegularised)
    functions[GiNaC::prototype(f.name, f.nargs)] = EncodeSerial(RegisteredFunction(f.name, f.nargs));
  for (const auto& dname : ocp.data_names)
    functions[GiNaC::prototype(dname, 1)] = EncodeSerial(RegisteredFunction(dname, 1));
}

// Definitions, inlined where used.
void ModelParser::ReadDefinitions() {
  // ---- definitions (inlined where used) ----
  if (YAML::Node defs = root["definitions"]) {
    if (!defs.IsMap()) reader.Fail(defs, "'definitions' must be a mapping name: expression");
    for (auto it = defs.begin(); it != defs.end(); ++it) {
      std::string name = it->first.as<std::string>();
      reader.Declare(it->first, name, "definition");
      table[name] = Parse(it->second, "definition '" + name + "'");
    }
  }
}

// The dynamics in the implicit form A(x) der(x) + b(x, u) = 0, from `ode:`, `implicit:` or `lagrangian:`.
void ModelParser::ReadDynamics() {
  // ---- dynamics: residuals linear in der(x) -> A(x) der(x) + b(x, u) = 0 ----
  n_user = ocp.free_final ? n - 1 : n;
  std::vector<bool> is_mechanical(n, false);
  for (const auto& [q, v] : mechanical) is_mechanical[q] = is_mechanical[v] = true;
  const int n_rest = n_user - 2 * static_cast<int>(mechanical.size());  // states of `dynamics:`
  std::vector<ex> residuals;
  std::vector<YAML::Node> residual_nodes;
  std::vector<std::string> residual_names;
  if (lagrangian)
    LagrangeEquations(reader, ocp, lagrangian, table, mechanical, constant_adder, parser, *expander, residuals,
                      residual_nodes, residual_names, holonomic);
  if (lagrangian) independent = ReadIndependent(reader, ocp, lagrangian, mechanical, holonomic, table_parser);
  YAML::Node dyn = root["dynamics"];
  if (!dyn && (n_rest > 0 || !lagrangian)) dyn = reader.Required(root, "dynamics", root);
  if (dyn && (!dyn.IsMap() || dyn.size() != 1 || !(dyn["ode"] || dyn["implicit"])))
    reader.Fail(dyn, "'dynamics' must contain exactly one of 'ode:' (x: F, meaning x' = F) or 'implicit:' (a list of residuals with der())");
  if (!dyn) {
  } else if (YAML::Node ode = dyn["ode"]) {
    if (!ode.IsMap()) reader.Fail(ode, "'ode' must be a mapping state: right-hand side");
    std::vector<ex> rhs(n_user);
    std::vector<bool> seen(n_user, false);
    std::vector<YAML::Node> nodes(n_user);
    for (auto it = ode.begin(); it != ode.end(); ++it) {
      std::string name = it->first.as<std::string>();
      if (ocp.free_final && name == free_name)
        reader.Fail(it->first, "'" + name + "' is the free final value: its equation " + name + "' = 0 is implied; remove it from 'ode'");
      auto pos = std::find(ocp.state_names.begin(), ocp.state_names.begin() + n_user, name);
      if (pos == ocp.state_names.begin() + n_user)
        reader.Fail(it->first, "'" + name + "' in 'ode' is not a state" +
                                   DidYouMean(name, std::vector<std::string>(ocp.state_names.begin(), ocp.state_names.begin() + n_user)));
      int i = static_cast<int>(pos - ocp.state_names.begin());
      if (is_mechanical[i])
        reader.Fail(it->first, "state '" + name + "' is a generalised coordinate or rate of 'lagrangian:' and has its equation there");
      if (seen[i]) reader.Fail(it->first, "state '" + name + "' has two equations in 'ode'");
      seen[i] = true;
      ex f = Parse(it->second, "the equation of '" + name + "'");
      if (DependsOnAny(f, ocp.xdot) >= 0)
        reader.Fail(it->second, "the right-hand side of '" + name + "' contains der(); use 'implicit:' for implicit dynamics");
      rhs[i] = f;
      nodes[i] = it->second;
    }
    for (int i = 0; i < n_user; ++i) {
      if (is_mechanical[i]) continue;
      if (!seen[i]) reader.Fail(ode, "state '" + ocp.state_names[i] + "' has no equation in 'ode'");
      residuals.push_back(ocp.xdot[i] - rhs[i]);
      residual_nodes.push_back(nodes[i]);
      residual_names.push_back("dynamics " + ocp.state_names[i]);
    }
  } else {
    YAML::Node imp = dyn["implicit"];
    if (!imp.IsSequence()) reader.Fail(imp, "'implicit' must be a list of residuals");
    if (static_cast<int>(imp.size()) != n_rest)
      reader.Fail(imp, "'implicit' has " + std::to_string(imp.size()) + " residuals but the model has " +
                           std::to_string(n_rest) + " states" + (lagrangian ? " outside 'lagrangian:'" : ""));
    for (size_t k = 0; k < imp.size(); ++k) {
      residuals.push_back(Parse(imp[k], "implicit residual " + std::to_string(k + 1)));
      residual_nodes.push_back(imp[k]);
      residual_names.push_back("dynamics " + std::to_string(k + 1) + " (line " +
                               std::to_string(imp[k].Mark().line + 1) + ")");
    }
  }
  ocp.A = GiNaC::matrix(n, n);
  ocp.b.assign(n, 0);
  exmap no_rates;
  for (int i = 0; i < n; ++i) no_rates[ocp.xdot[i]] = 0;
  std::vector<bool> column_used(n, false);
  for (int i = 0; i < n_user; ++i) {
    const ex& r = residuals[i];
    bool any = false;
    for (int j = 0; j < n; ++j) {
      if (!r.has(ocp.xdot[j])) continue;
      ex a = r.diff(ocp.xdot[j]);
      if (DependsOnAny(a, ocp.xdot) >= 0)
        reader.Fail(residual_nodes[i], "residual '" + residual_names[i] + "' is not linear in der(" +
                                           ocp.state_names[j] + "): the dynamics must be A(x) der(x) + b(x, u) = 0");
      if (DependsOnAny(a, ocp.u) >= 0)
        reader.Fail(residual_nodes[i], "the coefficient of der(" + ocp.state_names[j] + ") in residual '" +
                                           residual_names[i] + "' depends on a control: A may depend on the states only");
      // The discretisation carries A(x)^T lambda from node to node (method.md section 3); an A that
      // also varies with z would need the explicit rate d(A^T lambda)/dz in the costate equation.
      std::vector<GiNaC::realsymbol> z_and_data(ocp.d);
      z_and_data.insert(z_and_data.end(), ocp.dd.begin(), ocp.dd.end());
      z_and_data.push_back(expander->z_original);
      if (const int q = DependsOnAny(a, z_and_data); q >= 0)
        reader.Fail(residual_nodes[i], "the coefficient of der(" + ocp.state_names[j] + ") in residual '" +
                                           residual_names[i] + "' depends on " +
                                           (q == static_cast<int>(z_and_data.size()) - 1
                                                ? "the independent variable '" + ocp.independent + "'"
                                                : "data function '" + ocp.data_names[q % ocp.d.size()] + "'") +
                                           ": A may depend on the states only (divide the residual by that factor)");
      ocp.A(i, j) = a;
      if (!a.is_zero()) any = column_used[j] = true;
    }
    if (!any)
      reader.Fail(residual_nodes[i], "residual '" + residual_names[i] +
                                         "' contains no der(): algebraic equations (index-1 DAEs) are not supported yet");
    ocp.b[i] = r.subs(no_rates);
  }
  for (int j = 0; j < n_user; ++j)
    if (!column_used[j]) reader.Fail(dyn, "no residual contains der(" + ocp.state_names[j] + "): A(x) would be singular");
  ocp.equation_names.clear();
  for (int j = 0; j < n; ++j) ocp.equation_names.push_back("costate " + ocp.state_names[j]);
  for (int i = 0; i < n_user; ++i) ocp.equation_names.push_back(residual_names[i]);
}

// The Lagrange cost and constraints_at_ends (the end costs are read by Endpoint, after the rescaling).
void ModelParser::ReadCost() {
  // ---- cost ----
  cost = root["cost"];
  if (!cost) reader.Fail(root, "missing section 'cost' (lagrange:, initial:, final:)");
  if (!cost.IsMap()) reader.Fail(cost, "'cost' must be a mapping with lagrange:, initial:, final:");
  for (auto it = cost.begin(); it != cost.end(); ++it) {
    std::string key = it->first.as<std::string>();
    if (key != "lagrange" && key != "initial" && key != "final" && key != "constraints_at_ends")
      reader.Fail(it->first, "unknown cost term '" + key + "'" +
                                 DidYouMean(key, {"lagrange", "initial", "final", "constraints_at_ends"}));
  }
  if (cost["lagrange"]) {
    lagrange = Parse(cost["lagrange"], "the Lagrange cost");
    if (DependsOnAny(lagrange, ocp.xdot) >= 0) reader.Fail(cost["lagrange"], "the Lagrange cost cannot contain der()");
  }
  // constraints_at_ends: LENGTH adds LENGTH times the state constraints' penalties at each end to
  // that end's cost. The integral of the penalties only sees the midpoints, so a free end state could
  // otherwise break every constraint at its node (the seed paper, section 3: the constraints must act
  // on the boundary values in the discretised problem).
  if (cost["constraints_at_ends"]) {
    ends_length = Parse(cost["constraints_at_ends"], "constraints_at_ends");
    bool constant = !ends_length.has(expander->z_original);
    for (const auto* group : {&ocp.x, &ocp.u, &ocp.d}) constant = constant && DependsOnAny(ends_length, *group) < 0;
    if (!constant) reader.Fail(cost["constraints_at_ends"], "constraints_at_ends is a length: a number or constants only");
  }
}

// Control bounds: penalties with a closed-form inverse of P'.
void ModelParser::ReadControlBounds() {
  // ---- control bounds (penalties with a closed-form inverse of P') ----
  if (YAML::Node cb = root["controls_bounds"]) {
    if (!cb.IsMap()) reader.Fail(cb, "'controls_bounds' must be a mapping control: {min:, max:, penalty:, epsilon:, tolerance:}");
    for (auto it = cb.begin(); it != cb.end(); ++it) {
      std::string name = it->first.as<std::string>();
      auto pos = std::find(ocp.control_names.begin(), ocp.control_names.end(), name);
      if (pos == ocp.control_names.end())
        reader.Fail(it->first, "'" + name + "' in 'controls_bounds' is not a control" + DidYouMean(name, ocp.control_names));
      YAML::Node spec = it->second;
      if (!spec.IsMap() || !spec["min"] || !spec["max"])
        reader.Fail(spec, "the bound of control '" + name + "' needs min: and max:");
      for (auto k = spec.begin(); k != spec.end(); ++k) {
        std::string key = k->first.as<std::string>();
        if (key != "min" && key != "max" && key != "penalty" && key != "epsilon" && key != "tolerance")
          reader.Fail(k->first, "unknown key '" + key + "' in the bound of '" + name + "'" +
                                    DidYouMean(key, {"min", "max", "penalty", "epsilon", "tolerance"}));
      }
      ControlPenalty p;
      p.control = static_cast<int>(pos - ocp.control_names.begin());
      for (const auto& q : control_penalties)
        if (q.control == p.control) reader.Fail(it->first, "control '" + name + "' has two bounds");
      p.family = spec["penalty"] ? reader.Scalar(spec["penalty"], "penalty") : "cos_log";
      if (p.family != "cos_log" && p.family != "quadratic")
        reader.Fail(spec["penalty"], "unknown penalty family '" + p.family + "' for a control bound" +
                                         DidYouMean(p.family, {"cos_log", "quadratic"}) + " (known: cos_log, quadratic)");
      p.a = Parse(spec["min"], "the lower bound of '" + name + "'");
      p.b = Parse(spec["max"], "the upper bound of '" + name + "'");
      if (DependsOnAny(p.a, ocp.u) >= 0 || DependsOnAny(p.b, ocp.u) >= 0)
        reader.Fail(spec, "the bounds of '" + name + "' cannot depend on a control");
      {  // with the constants at their defaults (bounds that depend on states are not checked)
        exmap defaults;
        for (size_t k = 0; k < ocp.c.size(); ++k) defaults[ocp.c[k]] = ocp.constant_defaults[k];
        ex a = GiNaC::evalf(p.a.subs(defaults)), b = GiNaC::evalf(p.b.subs(defaults));
        if (GiNaC::is_a<numeric>(a) && GiNaC::is_a<numeric>(b) && !(GiNaC::ex_to<numeric>(a) < GiNaC::ex_to<numeric>(b)))
          reader.Fail(spec, "the bound of '" + name + "' has min >= max");
      }
      double eps = spec["epsilon"] ? reader.Number(spec["epsilon"], "epsilon") : 1e-3;
      double tol = spec["tolerance"] ? reader.Number(spec["tolerance"], "tolerance") : 1e-2;
      if (!(eps > 0)) reader.Fail(spec["epsilon"], "epsilon must be positive");
      if (!(tol > 0 && tol < 1)) reader.Fail(spec["tolerance"], "tolerance must be in (0, 1)");
      p.eps = AddConstant(it->first, name + "_epsilon", eps, COSTATE_CONSTANT_PENALTY);
      p.tol = AddConstant(it->first, name + "_tolerance", tol, COSTATE_CONSTANT_PENALTY);
      ex P = p.family == "cos_log" ? CosLogBarrier(ocp.u[p.control], p.a, p.b, p.eps, p.tol)
                                   : QuadraticPenalty(ocp.u[p.control], p.a, p.b, p.eps, p.tol);
      penalty += P;
      p.P = P;
      control_penalties.push_back(p);
    }
  }
}

// Path constraints: exterior penalties or log barriers.
void ModelParser::ReadPathConstraints() {
  // ---- path constraints ----
  if (YAML::Node pc = root["constraints"]) {
    if (!pc.IsMap()) reader.Fail(pc, "'constraints' must be a mapping name: {expr:, min:, max:, penalty:, epsilon:, tolerance:}");
    for (auto it = pc.begin(); it != pc.end(); ++it) {
      std::string name = it->first.as<std::string>();
      YAML::Node spec = it->second;
      if (!spec.IsMap() || !spec["expr"]) reader.Fail(spec, "constraint '" + name + "' needs expr: (meaning expr <= 0, or with min:/max:)");
      for (auto k = spec.begin(); k != spec.end(); ++k) {
        std::string key = k->first.as<std::string>();
        if (key != "expr" && key != "min" && key != "max" && key != "penalty" && key != "epsilon" && key != "tolerance" &&
            key != "smoothing")
          reader.Fail(k->first, "unknown key '" + key + "' in constraint '" + name + "'" +
                                    DidYouMean(key, {"expr", "min", "max", "penalty", "epsilon", "tolerance", "smoothing"}));
      }
      std::string family = spec["penalty"] ? reader.Scalar(spec["penalty"], "penalty") : "exterior";
      if (family != "exterior" && family != "log_barrier")
        reader.Fail(spec["penalty"], "unknown penalty family '" + family + "' for a path constraint" +
                                         DidYouMean(family, {"exterior", "log_barrier"}) + " (known: exterior, log_barrier)");
      if (spec["smoothing"] && family != "exterior")
        reader.Fail(spec["smoothing"], "smoothing is an option of the exterior penalty, not of " + family);
      ex e = Parse(spec["expr"], "constraint '" + name + "'");
      if (DependsOnAny(e, ocp.xdot) >= 0) reader.Fail(spec["expr"], "constraint '" + name + "' cannot contain der()");
      double eps = spec["epsilon"] ? reader.Number(spec["epsilon"], "epsilon") : 1e-3;
      double tol = spec["tolerance"] ? reader.Number(spec["tolerance"], "tolerance") : 1e-2;
      if (!(eps > 0)) reader.Fail(spec["epsilon"], "epsilon must be positive");
      if (!(tol > 0)) reader.Fail(spec["tolerance"], "tolerance must be positive");
      reader.Declare(it->first, name, "constraint");
      ex ceps = AddConstant(it->first, name + "_epsilon", eps, COSTATE_CONSTANT_PENALTY);
      ex ctol = AddConstant(it->first, name + "_tolerance", tol, COSTATE_CONSTANT_PENALTY);
      ex csmooth;
      if (family == "exterior") {
        const double smooth = spec["smoothing"] ? reader.Number(spec["smoothing"], "smoothing") : 0.05;
        if (!(smooth > 0)) reader.Fail(spec["smoothing"], "smoothing must be positive");
        csmooth = AddConstant(it->first, name + "_smoothing", smooth, COSTATE_CONSTANT_PENALTY);
      }
      std::vector<ex> sides;
      if (!spec["min"] && !spec["max"]) sides.push_back(e);
      if (spec["max"]) sides.push_back(e - Parse(spec["max"], "the upper limit of '" + name + "'"));
      if (spec["min"]) sides.push_back(Parse(spec["min"], "the lower limit of '" + name + "'") - e);
      for (const ex& side : sides) {
        const ex P = family == "exterior" ? ExteriorPenalty(side, ceps, ctol, csmooth) : LogBarrier(side, ceps, ctol);
        penalty += P;
        if (DependsOnAny(P, ocp.u) < 0) state_penalty += P;
      }
    }
  }
}

// The boundary conditions as maps x_i = L_i(rho), x_f = L_f(rho) (method.md section 1).
void ModelParser::ReadBoundary() {
  // ---- boundary conditions through maps x_i = L_i(rho), x_f = L_f(rho) (method.md section 1) ----
  bnode = root["boundary"];
  for (size_t k = 0; k < ocp.c.size(); ++k) boundary_table[ocp.constant_names[k]] = ocp.c[k];
  boundary_table["pi"] = GiNaC::Pi;
  boundary_table["Pi"] = GiNaC::Pi;
  if (bnode && !bnode.IsMap()) reader.Fail(bnode, "'boundary' must be a mapping with parameters:, initial:, final:, cyclic:");
  if (bnode)
    for (auto it = bnode.begin(); it != bnode.end(); ++it) {
      std::string key = it->first.as<std::string>();
      if (key != "parameters" && key != "initial" && key != "final" && key != "cyclic")
        reader.Fail(it->first, "unknown key '" + key + "' in 'boundary'" + DidYouMean(key, {"parameters", "initial", "final", "cyclic"}));
    }
  std::vector<YAML::Node> named_param_nodes;
  if (bnode && bnode["parameters"]) {
    YAML::Node ps = bnode["parameters"];
    auto add_param = [&](const YAML::Node& node, const std::string& name, double guess) {
      reader.Declare(node, name, "boundary parameter");
      ocp.param_names.push_back(name);
      ocp.rho.emplace_back(name);
      boundary_table[name] = ocp.rho.back();
      param_guess_named.push_back(guess);
      named_param_nodes.push_back(node);
      ocp.param_switch.push_back(-1);
      ocp.param_switch_value.push_back(0);
    };
    if (ps.IsSequence())
      for (const auto& p : ps) add_param(p, reader.Scalar(p, "a boundary parameter name"), 0.0);
    else if (ps.IsMap())
      for (auto it = ps.begin(); it != ps.end(); ++it)
        add_param(it->first, it->first.as<std::string>(), reader.Number(it->second, "the guess of a boundary parameter"));
    else
      reader.Fail(ps, "'parameters' must be a list of names or a mapping name: guess");
  }
  r_named = static_cast<int>(ocp.rho.size());
  ocp.L_initial.assign(n, GiNaC::ex());
  ocp.L_final.assign(n, GiNaC::ex());
  cyclic.assign(n, false);
  // Maps free of rho, for the default guess; an ex() is 0, so which states have one is kept apart
  // (a state fixed at 0 once counted as not fixed, and its guess lost the straight line).
  fixed_initial.assign(n, ex());
  fixed_final.assign(n, ex());
  has_fixed_initial.assign(n, false);
  has_fixed_final.assign(n, false);
  if (bnode && bnode["cyclic"]) {
    YAML::Node cy = bnode["cyclic"];
    if (!cy.IsSequence()) reader.Fail(cy, "'cyclic' must be a list of states");
    for (const auto& s : cy) {
      int i = StateIndex(s, reader.Scalar(s, "a state name"), "'cyclic'");
      if (cyclic[i]) reader.Fail(s, "state '" + ocp.state_names[i] + "' is listed twice in 'cyclic'");
      cyclic[i] = true;
    }
  }
  // An end given in independent coordinates (docs/model-format.md, "Independent coordinates"): every
  // generalised coordinate and rate follows from Independent::Map. A coordinate or rate not given is
  // free (parameter NAME_initial or NAME_final, guessed from the guess at that end). The offsets off
  // the manifold are zero at the initial end (the mechanism starts assembled) and free at the final
  // end (constraint1_final, constraint1_rate_final, ...), where the constraints' own motion decides
  // them (CheckConstraintModes).
  // The independent coordinates' values fixed at [initial, final] (for the default guess); which are
  // fixed is kept apart, as for the states, since an ex() is 0.
  independent_fixed.assign(2, std::vector<ex>(independent.names.size()));
  independent_has_fixed.assign(2, std::vector<bool>(independent.names.size(), false));
  std::vector<bool> initial_nodes = ReadEnd("initial", ocp.L_initial, fixed_initial, has_fixed_initial);
  std::vector<bool> final_nodes = ReadEnd("final", ocp.L_final, fixed_final, has_fixed_final);
  for (int i = 0; i < n; ++i) {
    if (cyclic[i]) {
      ocp.L_initial[i] = ocp.L_final[i] = ImplicitParam(ocp.state_names[i] + "_cyclic");
      continue;
    }
    if (ocp.L_initial[i].is_equal(GiNaC::ex()) && !initial_nodes[i]) ocp.L_initial[i] = ImplicitParam(ocp.state_names[i] + "_initial");
    if (ocp.L_final[i].is_equal(GiNaC::ex()) && !final_nodes[i]) ocp.L_final[i] = ImplicitParam(ocp.state_names[i] + "_final");
  }
  for (int j = 0; j < r_named; ++j) {
    bool used = false;
    for (int i = 0; i < n; ++i) used = used || ocp.L_initial[i].has(ocp.rho[j]) || ocp.L_final[i].has(ocp.rho[j]);
    if (!used) reader.Fail(named_param_nodes[j], "boundary parameter '" + ocp.param_names[j] + "' appears in no boundary map");
  }
  for (const auto& name : ocp.param_names)
    if (std::count(ocp.param_names.begin(), ocp.param_names.end(), name) > 1)
      reader.Fail(bnode, "boundary parameter name '" + name + "' is generated twice; rename the parameter");
  if (!holonomic.empty()) CheckConstraintModes(reader, ocp, independent, lagrangian, bnode);
}

// The initial guess (and the default: straight lines between fixed ends).
void ModelParser::ReadGuess() {
  // ---- initial guess ----
  guess = root["guess"];
  if (guess && !guess.IsMap()) reader.Fail(guess, "'guess' must be a mapping with states:, costates:, controls:");
  exmap z_guess_map;  // guesses are written in the original independent variable
  if (ocp.free_final) z_guess_map[expander->z_original] = ocp.z_initial + ocp.z * (ocp.z_final - ocp.z_initial);
  else z_guess_map[expander->z_original] = ocp.z;
  std::vector<ex> xg(n), lg(n, 0), ug(ocp.m(), 0);
  // The default guess of a quantity: the straight line between its fixed ends, else the fixed end, else zero.
  for (int i = 0; i < n; ++i) xg[i] = StraightLine(has_fixed_initial[i], fixed_initial[i], has_fixed_final[i], fixed_final[i]);
  if (ocp.free_final) xg[n - 1] = ocp.z_final;
  for (const auto& p : control_penalties) ug[p.control] = (p.a + p.b) / 2;
  for (size_t k = 0; k < ocp.c.size(); ++k) guess_table[ocp.constant_names[k]] = ocp.c[k];
  guess_table[ocp.independent] = expander->z_original;
  guess_table["pi"] = GiNaC::Pi;
  guess_table["Pi"] = GiNaC::Pi;
  if (guess)
    for (auto it = guess.begin(); it != guess.end(); ++it) {
      std::string key = it->first.as<std::string>();
      if (key != "states" && key != "costates" && key != "controls" && key != "parameters")
        reader.Fail(it->first, "unknown key '" + key + "' in 'guess'" + DidYouMean(key, {"states", "costates", "controls", "parameters"}));
    }
  ReadGuessEntries("states", ocp.state_names, xg);
  // The guess of the independent coordinates (given, else the straight line between the values fixed
  // at the ends, else the fixed end, else 0) and of their rates (given, else the time derivative of the
  // coordinate's guess), mapped onto the manifold: a start that satisfies the constraints. Used unless
  // the guess gives the generalised coordinates themselves.
  std::vector<ex> theta_guess(independent.names.size()), omega_guess(independent.names.size());
  if (independent.Present()) {
    std::vector<bool> given(independent.names.size() * 2, false);
    bool any_given = false;
    std::string natural_given;  // a generalised coordinate or rate the guess names
    if (guess && guess["states"] && guess["states"].IsMap())
      for (auto it = guess["states"].begin(); it != guess["states"].end(); ++it) {
        bool is_rate = false;
        const std::string name = it->first.as<std::string>();
        const int j = independent.IndexOf(name, &is_rate);
        if (j >= 0) {
          (is_rate ? omega_guess : theta_guess)[j] = ParseWith(guess_table, it->second, "the guess of '" + name + "'");
          given[2 * j + is_rate] = any_given = true;
        }
        for (const auto& [q, v] : mechanical)
          if (name == ocp.state_names[q] || name == ocp.state_names[v]) natural_given = name;
        if (any_given && !natural_given.empty())
          reader.Fail(guess["states"], "the guess gives the independent coordinates and also the generalised coordinate or rate '" +
                                           natural_given + "': guess the mechanism's state one way");
      }
    for (size_t j = 0; j < independent.names.size(); ++j) {
      if (!given[2 * j])
        theta_guess[j] = StraightLine(independent_has_fixed[0][j], independent_fixed[0][j], independent_has_fixed[1][j],
                                       independent_fixed[1][j]);
      if (!given[2 * j + 1]) omega_guess[j] = theta_guess[j].diff(expander->z_original);
    }
    if (natural_given.empty()) {
      std::vector<ex> mapped(n), zeros(holonomic.size(), 0);
      independent.Map(ocp, theta_guess, omega_guess, zeros, zeros, mapped);
      for (const auto& [q, v] : mechanical) xg[q] = mapped[q], xg[v] = mapped[v];
    }
  }
  ReadGuessEntries("costates", ocp.state_names, lg);
  ReadGuessEntries("controls", ocp.control_names, ug);
  if (guess && guess["parameters"]) {
    std::vector<std::string> named(ocp.param_names.begin(), ocp.param_names.begin() + r_named);
    std::vector<ex> pg(param_guess_named.begin(), param_guess_named.end());
    ReadGuessEntries("parameters", named, pg);
    for (int j = 0; j < r_named; ++j) param_guess_named[j] = pg[j];
  }
  for (int i = 0; i < n; ++i) ocp.y_guess.push_back(xg[i].subs(z_guess_map));
  for (int i = 0; i < n; ++i) ocp.y_guess.push_back(lg[i].subs(z_guess_map));
  for (int j = 0; j < ocp.m(); ++j) ocp.u_guess.push_back(ug[j].subs(z_guess_map));
  for (int j = 0; j < ocp.r(); ++j) {
    if (j < r_named) { ocp.param_guess.push_back(param_guess_named[j]); continue; }
    // A free independent coordinate or rate at an end: its guess there; an offset: 0.
    auto end_guess = std::find_if(independent_guesses.begin(), independent_guesses.end(), [&](const EndGuess& g) { return g.param == j; });
    if (end_guess != independent_guesses.end()) {
      const ex& e = (end_guess->rate ? omega_guess : theta_guess)[end_guess->coordinate];
      ocp.param_guess.push_back(e.subs(expander->z_original == (end_guess->at_final ? ocp.ZFinal() : ex(ocp.z_initial))));
      continue;
    }
    // An implicit parameter is the value of one state at one end: guess it from the guessed end state.
    ex guess_j = 0;
    for (int i = 0; i < n && guess_j.is_zero(); ++i) {
      if (ocp.L_initial[i].is_equal(ocp.rho[j])) guess_j = ocp.x0[i];
      else if (ocp.L_final[i].is_equal(ocp.rho[j])) guess_j = ocp.xN[i];
    }
    ocp.param_guess.push_back(guess_j);
  }
}

// The free final value rescaled to [0, 1] (method.md section 2), the end costs and the control bounds.
void ModelParser::Rescale() {
  // ---- the free final value: rescale to [0, 1] (method.md section 2) ----
  ex scale = 1;
  exmap z_map;
  if (ocp.free_final) {
    scale = ocp.x[n - 1] - ocp.z_initial;
    z_map[expander->z_original] = ocp.z_initial + ocp.z * scale;
    ocp.A(n - 1, n - 1) = 1;  // z_f' = 0
    ocp.b[n - 1] = 0;
    ocp.equation_names.push_back("dynamics " + ocp.state_names[n - 1] + " (constant)");
  } else {
    z_map[expander->z_original] = ocp.z;
  }
  for (int i = 0; i < n_user; ++i) {
    for (int j = 0; j < n; ++j) ocp.A(i, j) = ocp.A(i, j).subs(z_map);
    ocp.b[i] = (scale * ocp.b[i]).subs(z_map);
  }
  ocp.lagrange = (scale * (lagrange + penalty)).subs(z_map);
  ocp.penalty = (scale * penalty).subs(z_map);
  ocp.q_initial = Endpoint("initial", ocp.x0, ocp.d0, ocp.z_initial);
  ocp.q_final = Endpoint("final", ocp.xN, ocp.dN, ocp.free_final ? ex(ocp.xN[n - 1]) : ocp.ZFinal());

  ocp.u_lower.assign(ocp.m(), -ocp.infinity);
  ocp.u_upper.assign(ocp.m(), ocp.infinity);
  for (const auto& p : control_penalties) {
    if (p.family != "cos_log") continue;  // only a barrier is a hard bound; a quadratic penalty allows excursions
    ocp.u_lower[p.control] = p.a.subs(z_map);
    ocp.u_upper[p.control] = p.b.subs(z_map);
  }
  // Control penalties recorded for the closed-form elimination (DeriveConditions).
  for (const auto& p : control_penalties) {
    Ocp::ControlBound bound;
    bound.control = p.control;
    bound.inverse = [family = p.family, a = p.a.subs(z_map), b = p.b.subs(z_map), eps = p.eps,
                     tol = p.tol](const ex& r) {
      return family == "cos_log" ? CosLogInverse(r, a, b, eps, tol) : QuadraticInverse(r, a, b, eps, tol);
    };
    bound.derivative = p.P.diff(ocp.u[p.control]).subs(z_map);
    bound.scale = scale;
    ocp.control_bounds.push_back(bound);
  }
}

// Continuation blends must name constants (settings.cpp reads the values; a typo would blend nothing).
void ModelParser::CheckContinuation() {
  // Continuation blends must name constants (settings.cpp reads the values; a typo would blend nothing).
  if (YAML::Node cont = root["continuation"]; cont && cont.IsSequence()) {
    int index = 0;
    for (const auto& phase : cont) {
      ++index;
      if (!phase.IsMap() || !phase["blend"] || !phase["blend"].IsMap()) continue;
      const std::string phase_name = phase["name"] ? phase["name"].as<std::string>() : "phase " + std::to_string(index);
      for (auto it = phase["blend"].begin(); it != phase["blend"].end(); ++it) {
        std::string name = it->first.as<std::string>();
        if (std::find(ocp.constant_names.begin(), ocp.constant_names.end(), name) == ocp.constant_names.end())
          reader.Fail(it->first, "unknown constant '" + name + "' in the blend of continuation phase '" + phase_name + "'" +
                                     DidYouMean(name, ocp.constant_names));
      }
    }
  }

  ocp.boundary_names.clear();
  for (int i = 0; i < n; ++i) ocp.boundary_names.push_back("initial " + ocp.state_names[i]);
  for (int i = 0; i < n; ++i) ocp.boundary_names.push_back("final " + ocp.state_names[i]);
  for (int j = 0; j < ocp.r(); ++j)
    ocp.boundary_names.push_back((ocp.param_switch[j] >= 0 ? "switchable " : "transversality ") + ocp.param_names[j]);
}

}  // namespace

Ocp ParseModel(const std::string& path) {
  try {
    return ModelParser(path).Parse();
  } catch (const YAML::Exception& e) {  // a node of another kind than the reader expects (a key that is a list, ...)
    throw ModelError(path, e.mark.is_null() ? 0 : e.mark.line + 1, e.mark.column + 1, "unexpected YAML structure: " + e.msg);
  }
}

}  // namespace costate::symbolic
