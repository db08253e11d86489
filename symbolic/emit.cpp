// C++ emission of the derived conditions (the plugin ABI of plugin/include/costate/abi.h).
//
// Each function is printed in static single assignment form: every distinct subexpression of all
// the outputs of the function becomes one `const double tK = ...;`, found through a map keyed by
// GiNaC's structural order. That is full common-subexpression elimination across the outputs of a
// block. The traversal order is GiNaC's canonical order, so the same model gives the same bytes.
// Large blocks are split into parts in separate files so they compile in parallel.
#include "emit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "costate/abi.h"

namespace costate::symbolic {

using GiNaC::ex;
using GiNaC::numeric;

extern const char* const kAbiHeaderText;  // abi.h, embedded at build time (abi_header.cpp)

namespace {

std::string Literal(double v) {
  if (std::isnan(v) || std::isinf(v)) throw BuildError("a non-finite constant appears in the model");
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return v < 0 ? "(" + s + ")" : s;
}

class FunctionWriter {
 public:
  explicit FunctionWriter(const std::map<ex, std::string, GiNaC::ex_is_less>& inputs) : inputs_(inputs) {}

  std::string Value(const ex& e) {
    if (GiNaC::is_a<numeric>(e)) {
      const numeric& num = GiNaC::ex_to<numeric>(e);
      if (!num.is_real()) throw BuildError("a complex number appears in the model equations");
      return Literal(num.to_double());
    }
    if (GiNaC::is_a<GiNaC::constant>(e)) return Literal(GiNaC::ex_to<numeric>(e.evalf()).to_double());
    if (GiNaC::is_a<GiNaC::symbol>(e)) {
      auto it = inputs_.find(e);
      if (it == inputs_.end())
        throw BuildError("internal: symbol '" + GiNaC::ex_to<GiNaC::symbol>(e).get_name() +
                         "' has no input in this generated function");
      return it->second;
    }
    auto hit = memo_.find(e);
    if (hit != memo_.end()) return hit->second;
    std::string rhs = Compound(e);
    std::string name = "t" + std::to_string(next_++);
    body_ << "  const double " << name << " = " << rhs << ";\n";
    memo_.emplace(e, name);
    return name;
  }

  std::string body() const { return body_.str(); }

 private:
  // A structural hash that does not depend on memory addresses: GiNaC orders the operands of sums
  // and products by hashes seeded with type-info addresses, which vary between processes (ASLR).
  // Emitting operands sorted by this key makes the output byte-for-byte reproducible.
  std::uint64_t Key(const ex& e) {
    auto hit = keys_.find(e);
    if (hit != keys_.end()) return hit->second;
    auto mix = [](std::uint64_t h, std::uint64_t v) { return (h ^ v) * 1099511628211ull; };
    std::uint64_t h = 1469598103934665603ull;
    auto text = [&](const std::string& t) {
      for (unsigned char ch : t) h = mix(h, ch);
    };
    if (GiNaC::is_a<GiNaC::symbol>(e)) {
      text("s" + GiNaC::ex_to<GiNaC::symbol>(e).get_name());
    } else if (GiNaC::is_a<numeric>(e) || GiNaC::is_a<GiNaC::constant>(e)) {
      std::ostringstream s;
      s << "n" << e;
      text(s.str());
    } else {
      std::vector<std::uint64_t> children;
      for (size_t i = 0; i < e.nops(); ++i) children.push_back(Key(e.op(i)));
      if (GiNaC::is_a<GiNaC::add>(e)) text("+");
      else if (GiNaC::is_a<GiNaC::mul>(e)) text("*");
      else if (GiNaC::is_a<GiNaC::power>(e)) text("^");
      else if (GiNaC::is_a<GiNaC::function>(e)) text("f" + GiNaC::ex_to<GiNaC::function>(e).get_name());
      else text("?");
      if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e)) std::sort(children.begin(), children.end());
      for (std::uint64_t c : children) h = mix(h, c);
    }
    keys_.emplace(e, h);
    return h;
  }

  // Operands of a sum or product in the reproducible order of Key.
  std::string Joined(const ex& e, const char* op) {
    std::vector<std::pair<std::uint64_t, size_t>> order;
    for (size_t i = 0; i < e.nops(); ++i) order.push_back({Key(e.op(i)), i});
    std::sort(order.begin(), order.end());
    std::string s;
    for (size_t k = 0; k < order.size(); ++k) s += (k ? op : "") + Value(e.op(order[k].second));
    return s;
  }

  std::string Compound(const ex& e) {
    if (GiNaC::is_a<GiNaC::add>(e)) return Joined(e, " + ");
    if (GiNaC::is_a<GiNaC::mul>(e)) return Joined(e, " * ");
    if (GiNaC::is_a<GiNaC::power>(e)) return Power(e.op(0), e.op(1));
    if (GiNaC::is_a<GiNaC::function>(e)) return Function(e);
    std::ostringstream s;
    s << e;
    throw BuildError("cannot emit C++ for the expression '" + s.str() + "'");
  }

  std::string Power(const ex& base, const ex& exponent) {
    std::string b = Value(base);
    if (GiNaC::is_a<numeric>(exponent)) {
      const numeric& k = GiNaC::ex_to<numeric>(exponent);
      if (k.is_integer()) {
        long p = k.to_long();
        long a = std::labs(p);
        std::string prod;
        if (a <= 4) {
          for (long i = 0; i < a; ++i) prod += (i ? " * " : "") + b;
        } else {
          prod = "std::pow(" + b + ", " + std::to_string(a) + ".0)";
        }
        if (p == 0) return "1.0";
        return p > 0 ? prod : "1.0 / (" + prod + ")";
      }
      if (k == numeric(1, 2)) return "std::sqrt(" + b + ")";
      if (k == numeric(-1, 2)) return "1.0 / std::sqrt(" + b + ")";
      if (k == numeric(3, 2)) return b + " * std::sqrt(" + b + ")";
      if (k == numeric(-3, 2)) return "1.0 / (" + b + " * std::sqrt(" + b + "))";
    }
    return "std::pow(" + b + ", " + Value(exponent) + ")";
  }

  std::string Function(const ex& e) {
    static const std::map<std::string, std::string> names = {
        {"sin", "std::sin"},   {"cos", "std::cos"},   {"tan", "std::tan"},     {"exp", "std::exp"},
        {"log", "std::log"},   {"atan", "std::atan"}, {"asin", "std::asin"},   {"acos", "std::acos"},
        {"sinh", "std::sinh"}, {"cosh", "std::cosh"}, {"tanh", "std::tanh"},   {"atan2", "std::atan2"},
        {"abs", "std::fabs"},  {"asinh", "std::asinh"}, {"acosh", "std::acosh"}, {"atanh", "std::atanh"}};
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    std::vector<std::string> args;
    for (size_t i = 0; i < e.nops(); ++i) args.push_back(Value(e.op(i)));
    auto it = names.find(name);
    if (it != names.end()) {
      std::string s = it->second + "(";
      for (size_t i = 0; i < args.size(); ++i) s += (i ? ", " : "") + args[i];
      return s + ")";
    }
    if (name == "csgn") return "(" + args[0] + " > 0.0 ? 1.0 : (" + args[0] + " < 0.0 ? -1.0 : 0.0))";
    throw BuildError("the function '" + name + "' has no C++ equivalent in generated code");
  }

  const std::map<ex, std::string, GiNaC::ex_is_less>& inputs_;
  std::map<ex, std::string, GiNaC::ex_is_less> memo_;
  std::map<ex, std::uint64_t, GiNaC::ex_is_less> keys_;
  std::ostringstream body_;
  int next_ = 0;
};

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    if (ch == '\n') { out += "\\n"; continue; }
    out += ch;
  }
  return out + "\"";
}

// names[i], or "entry i" where a list is shorter than its block.
std::string At(const std::vector<std::string>& names, int i) {
  return i >= 0 && i < static_cast<int>(names.size()) ? names[i] : "entry " + std::to_string(i);
}

}  // namespace

Emitter::Emitter(const Ocp& ocp, const GenerateOptions& options, std::string out_dir)
    : ocp_(ocp), options_(options), out_dir_(std::move(out_dir)) {
  const int n = ocp.n();
  for (int i = 0; i < n; ++i) {
    point_inputs_[ocp.x[i]] = "y[" + std::to_string(i) + "]";
    point_inputs_[ocp.lambda[i]] = "y[" + std::to_string(n + i) + "]";
    boundary_inputs_[ocp.x0[i]] = "y0[" + std::to_string(i) + "]";
    boundary_inputs_[ocp.l0[i]] = "y0[" + std::to_string(n + i) + "]";
    boundary_inputs_[ocp.xN[i]] = "yN[" + std::to_string(i) + "]";
    boundary_inputs_[ocp.lN[i]] = "yN[" + std::to_string(n + i) + "]";
  }
  for (int i = 0; i < 2 * n; ++i) point_inputs_[ocp.v[i]] = "v[" + std::to_string(i) + "]";
  for (int j = 0; j < ocp.m(); ++j) point_inputs_[ocp.u[j]] = "u[" + std::to_string(j) + "]";
  for (size_t k = 0; k < ocp.c.size(); ++k) {
    point_inputs_[ocp.c[k]] = "c[" + std::to_string(k) + "]";
    boundary_inputs_[ocp.c[k]] = "c[" + std::to_string(k) + "]";
  }
  for (size_t k = 0; k < ocp.d.size(); ++k) {
    point_inputs_[ocp.d[k]] = "d[" + std::to_string(k) + "]";
    point_inputs_[ocp.dd[k]] = "dd[" + std::to_string(k) + "]";
    boundary_inputs_[ocp.d0[k]] = "d0[" + std::to_string(k) + "]";
    boundary_inputs_[ocp.dN[k]] = "dN[" + std::to_string(k) + "]";
  }
  for (int j = 0; j < ocp.r(); ++j) boundary_inputs_[ocp.rho[j]] = "rho[" + std::to_string(j) + "]";
  point_inputs_[ocp.z] = "z";
  point_inputs_[ocp.infinity] = "HUGE_VAL";

  // The legends: "//   y: [0] x, [1] v, [2] lambda_x, ..." one line per input array, wrapped.
  auto legend_line = [](const std::string& array, const std::vector<std::string>& names) {
    if (names.empty()) return std::string();
    std::string text = "  //   " + array + ":", line = text;
    text.clear();
    for (size_t i = 0; i < names.size(); ++i) {
      const std::string entry = " [" + std::to_string(i) + "] " + names[i] + (i + 1 < names.size() ? "," : "");
      if (line.size() + entry.size() > 110) {
        text += line + "\n";
        line = "  //     ";
      }
      line += entry;
    }
    return text + line + "\n";
  };
  std::vector<std::string> y_names(ocp.state_names);
  for (const auto& s : ocp.state_names) y_names.push_back("lambda_" + s);
  std::vector<std::string> v_names;
  for (const auto& s : y_names) v_names.push_back("der(" + s + ")");
  std::vector<std::string> dd_names;
  for (const auto& s : ocp.data_names) dd_names.push_back("d" + s + "/d" + ocp.independent);
  point_legend_ = "  // Inputs: z the independent variable" + std::string(ocp.free_final ? " (normalised)" : "") + "\n" +
                  legend_line("y", y_names) + legend_line("u", ocp.control_names) + legend_line("c", ocp.constant_names) +
                  legend_line("d", ocp.data_names) + legend_line("dd", dd_names) + legend_line("v", v_names);
  boundary_legend_ = "  // Inputs: y0 and yN as y at the two ends\n" + legend_line("y", y_names) +
                     legend_line("rho", ocp.param_names) + legend_line("c", ocp.constant_names) +
                     legend_line("d0 and dN", ocp.data_names);
}

std::string Emitter::Header() const {
  return "// Generated by " + std::string(kGeneratorVersion) + " from " + ocp_.file + "\n// model '" + ocp_.name +
         "', hash " + ocp_.hash + ". Do not edit: regenerate from the model file.\n";
}

void Emitter::WriteFile(const std::string& name, const std::string& text) {
  std::string path = out_dir_ + "/" + name;
  std::ofstream f(path, std::ios::binary);
  if (!f) throw BuildError("cannot write " + path);
  f << text;
  if (!f) throw BuildError("cannot write " + path);
  files_.push_back(path);
  if (name.size() > 4 && name.substr(name.size() - 4) == ".cpp") sources_.push_back(name);
}

std::string Emitter::Role(const std::string& role, const std::string& comment, const std::vector<ex>& outputs,
                          bool boundary, const std::vector<std::string>& entry_names, bool check_finite) {
  const std::string fname = "costate_" + role;
  const std::string point_type = boundary ? "costate_boundary_point" : "costate_point";
  const std::string prologue =
      boundary ? "  const double* y0 = p->y0; const double* yN = p->yN; const double* rho = p->rho;\n"
                 "  const double* c = p->c; const double* d0 = p->d0; const double* dN = p->dN;\n"
                 "  (void)y0; (void)yN; (void)rho; (void)c; (void)d0; (void)dN;\n"
               : "  const double z = p->z; const double* y = p->y; const double* u = p->u; const double* c = p->c;\n"
                 "  const double* d = p->d; const double* dd = p->dd; const double* v = p->v;\n"
                 "  (void)z; (void)y; (void)u; (void)c; (void)d; (void)dd; (void)v;\n";
  const auto& inputs = boundary ? boundary_inputs_ : point_inputs_;
  auto function_text = [&](const std::string& name, size_t begin, size_t end) {
    FunctionWriter w(inputs);
    std::vector<std::string> values;
    for (size_t i = begin; i < end; ++i) values.push_back(w.Value(outputs[i]));
    std::ostringstream s;
    s << "extern \"C\" int32_t " << name << "(const " << point_type << "* p, double* out) {\n"
      << (boundary ? boundary_legend_ : point_legend_) << prologue << w.body();
    for (size_t i = begin; i < end; ++i)
      s << "  out[" << i << "] = " << values[i - begin] << ";" << (i < entry_names.size() ? "  // " + entry_names[i] : "") << "\n";
    if (check_finite)
      s << "  for (int i = " << begin << "; i < " << end << "; ++i)\n"
        << "    if (!std::isfinite(out[i])) return COSTATE_NONFINITE;\n";
    s << "  return COSTATE_OK;\n}\n";
    return s.str();
  };
  const std::string includes = "#include <cmath>\n#include <cstdint>\n\n#include \"costate_abi.h\"\n\n";
  const size_t per_part = static_cast<size_t>(std::max(1, options_.max_outputs_per_part));
  std::ostringstream main;
  main << Header() << "// " << comment << "\n" << includes;
  if (outputs.size() <= per_part) {
    main << function_text(fname, 0, outputs.size());
  } else {
    std::ostringstream calls;
    int parts = 0;
    for (size_t begin = 0; begin < outputs.size(); begin += per_part, ++parts) {
      size_t end = std::min(outputs.size(), begin + per_part);
      std::string part = fname + "_p" + std::to_string(parts);
      WriteFile(role + "_p" + std::to_string(parts) + ".cpp",
                Header() + "// " + comment + " (outputs " + std::to_string(begin) + " to " + std::to_string(end - 1) +
                    ")\n" + includes + function_text(part, begin, end));
      main << "extern \"C\" int32_t " << part << "(const " << point_type << "* p, double* out);\n";
      calls << "  if (int32_t rc = " << part << "(p, out)) return rc;\n";
    }
    main << "\nextern \"C\" int32_t " << fname << "(const " << point_type << "* p, double* out) {\n"
         << calls.str() << "  return COSTATE_OK;\n}\n";
  }
  WriteFile(role + ".cpp", main.str());
  declarations_ << "extern \"C\" int32_t " << fname << "(const " << point_type << "* p, double* out);\n";
  return fname;
}

Emitter::Sparse Emitter::ToSparse(const GiNaC::matrix& m) {
  Sparse s;
  s.rows = static_cast<int>(m.rows());
  s.cols = static_cast<int>(m.cols());
  for (unsigned j = 0; j < m.cols(); ++j)  // compressed-column order, as abi.h requires
    for (unsigned i = 0; i < m.rows(); ++i)
      if (!m(i, j).is_zero()) {
        s.row.push_back(static_cast<int>(i));
        s.col.push_back(static_cast<int>(j));
        s.values.push_back(m(i, j));
      }
  return s;
}

GeneratedSources Emitter::Emit() {
  const Ocp& o = ocp_;
  std::ostringstream table;  // member assignments of the model table
  std::ostringstream arrays;
  // Emits the evaluator of a sparse block and its pattern arrays; returns the evaluator's name.
  auto sparse_block = [&](const std::string& member, const GiNaC::matrix& m, const std::string& comment, bool boundary,
                          const std::vector<std::string>& row_names, const std::vector<std::string>& col_names) {
    Sparse s = ToSparse(m);
    std::vector<std::string> entries;
    for (size_t e = 0; e < s.row.size(); ++e)
      entries.push_back("row " + std::to_string(s.row[e]) + " (" + At(row_names, s.row[e]) + "), d/d " + At(col_names, s.col[e]));
    std::string fn = Role(member, comment, s.values, boundary, entries);
    auto list = [](const std::vector<int>& v) {
      std::string t;
      for (size_t i = 0; i < v.size(); ++i) t += (i ? (i % 20 ? ", " : ",\n    ") : "") + std::to_string(v[i]);
      return t;
    };
    if (!s.row.empty()) {
      arrays << "static const int32_t " << member << "_row[] = {" << list(s.row) << "};\n";
      arrays << "static const int32_t " << member << "_col[] = {" << list(s.col) << "};\n";
    }
    table << "  m." << member << " = costate_pattern{" << s.rows << ", " << s.cols << ", " << s.row.size() << ", "
          << (s.row.empty() ? "nullptr" : member + "_row") << ", " << (s.row.empty() ? "nullptr" : member + "_col")
          << "};\n";
    return fn;
  };
  // The evaluators in the table's order: a role, what it computes, and either a sparse block
  // (with its pattern arrays) or a dense list of outputs. `when` leaves out what a model has not.
  struct Evaluator {
    const char* role;
    const char* comment;
    const GiNaC::matrix* block;  // sparse, or
    std::vector<ex> outputs;     // dense
    // The names of the block's rows (equations) and columns (unknowns); of a dense list's entries.
    const std::vector<std::string>* rows;
    const std::vector<std::string>* cols = nullptr;
    bool boundary = false;
    bool when = true;
    bool check_finite = true;
  };
  auto emit = [&](const std::vector<Evaluator>& evaluators) {
    for (const Evaluator& e : evaluators) {
      if (!e.when) continue;
      const std::string fn = e.block ? sparse_block(e.role, *e.block, e.comment, e.boundary, *e.rows, *e.cols)
                                     : Role(e.role, e.comment, e.outputs, e.boundary, *e.rows, e.check_finite);
      table << "  m.eval_" << e.role << " = " << fn << ";\n";
    }
  };
  const bool controls = o.m() > 0;
  // What the rows and columns are: the names of equations and unknowns (generated-code comments).
  std::vector<std::string> y_names(o.state_names), control_equations, dynamics, momenta, bound_names, guess_names;
  for (const auto& name : o.state_names) y_names.push_back("lambda_" + name);
  const std::vector<std::string>& equations = o.equation_names;
  for (int i = 0; i < o.n(); ++i) dynamics.push_back(At(o.equation_names, o.n() + i));
  for (const auto& name : o.state_names) momenta.push_back("(A^T lambda)_" + name);
  for (const auto& name : o.control_names) control_equations.push_back("the control equation of " + name);
  for (const char* side : {"lower bound of ", "upper bound of "})
    for (const auto& name : o.control_names) bound_names.push_back(side + name);
  guess_names = y_names;
  guess_names.insert(guess_names.end(), o.control_names.begin(), o.control_names.end());
  const std::vector<std::string> lagrange_names = {"f_p", "its penalty part"}, h_names = {"H"},
                                 endpoint_names = {"q_i", "q_f"};
  std::vector<ex> bounds(o.u_lower);
  bounds.insert(bounds.end(), o.u_upper.begin(), o.u_upper.end());
  std::vector<ex> guess(o.y_guess);
  guess.insert(guess.end(), o.u_guess.begin(), o.u_guess.end());
  emit({
      {"M", "M(y) = [[T, -A^T], [A, 0]], T = W^T - W (method.md section 2)", &o.M, {}, &equations, &y_names},
      {"dMv_dy", "d(M(y) v)/dy for the midpoint Jacobian blocks (method.md section 3)", &o.dMv_dy, {}, &equations, &y_names},
      {"n", "n(y, u) = (grad_x H, b) (method.md section 2)", nullptr, o.n_vec, &equations},
      {"dn_dy", "dn/dy", &o.dn_dy, {}, &equations, &y_names},
      {"dn_du", "dn/du", &o.dn_du, {}, &equations, &o.control_names},
      {"A", "A(x), the mass matrix of the dynamics A x' + b = 0", &o.A, {}, &dynamics, &o.state_names},
      {"g", "g(y, u) = grad_u H, the control equations", nullptr, o.g, &control_equations, nullptr, false, controls},
      {"dg_dy", "dg/dy", &o.dg_dy, {}, &control_equations, &y_names, false, controls},
      {"dg_du", "dg/du", &o.dg_du, {}, &control_equations, &o.control_names, false, controls},
  });
  if (!controls) {
    table << "  m.dg_dy = costate_pattern{0, " << 2 * o.n() << ", 0, nullptr, nullptr};\n";
    table << "  m.dg_du = costate_pattern{0, 0, 0, nullptr, nullptr};\n";
  }
  emit({
      {"W", "W = d(A^T lambda)/dx, with lambda the NLP multipliers (abi.h)", &o.W, {}, &momenta, &o.state_names},
      {"S_xx", "d2(lambda^T A(x) v)/dx2 for exact NLP Hessians (abi.h)", &o.S_xx, {}, &o.state_names, &o.state_names},
      {"u_bounds", "control bounds: lower (m) then upper (m)", nullptr, bounds, &bound_names, nullptr, false, controls, false},
      {"u_closed", "the controls solving g(y, u) = 0 in closed form (method.md section 3)", nullptr, o.u_closed,
       &o.control_names, nullptr, false, o.control_mode == ControlMode::kClosedForm},
      {"lagrange", "the integrand f_p and its penalty part", nullptr, {o.lagrange, o.penalty}, &lagrange_names},
      {"H", "H = f_p + lambda^T b, to compare candidate controls (the minimum principle)", nullptr, {o.H}, &h_names},
  });
  if (controls) {
    arrays << "static const int32_t control_periodic[] = {";
    for (int j = 0; j < o.m(); ++j) arrays << (j ? ", " : "") << o.u_periodic[j];
    arrays << "};\n";
    table << "  m.control_periodic = control_periodic;\n";
  }
  emit({
      {"guess", "the initial guess y(z), u(z) of the model file", nullptr, guess, &guess_names},
      {"dH_dc", "d/dc (f_p + lambda^T (A x' + b)), x' = v: the parameter sensitivity integrand", nullptr, o.dH_dc,
       &o.constant_names},
      {"bc", "boundary rows: x_i - L_i(rho), x_f - L_f(rho), transversality (method.md section 2)", nullptr, o.bc,
       &o.boundary_names, nullptr, true},
      {"bc_y0", "d bc / d y_0", &o.bc_y0, {}, &o.boundary_names, &y_names, true},
      {"bc_yN", "d bc / d y_N", &o.bc_yN, {}, &o.boundary_names, &y_names, true},
      {"bc_rho", "d bc / d rho", &o.bc_rho, {}, &o.boundary_names, &o.param_names, true},
      {"endpoint", "endpoint costs q_i, q_f", nullptr, {o.q_initial, o.q_final}, &endpoint_names, nullptr, true},
      {"param_guess", "the guess of the boundary parameters from the guessed end states", nullptr, o.param_guess,
       &o.param_names, nullptr, true},
      {"dq_dc", "the boundary part of dJ/dc", nullptr, o.dq_dc, &o.constant_names, nullptr, true},
  });

  // Names and the table.
  std::ostringstream model;
  auto names = [&](const std::string& id, const std::vector<std::string>& v) {
    if (v.empty()) {
      table << "  m." << id << " = nullptr;\n";
      return;
    }
    arrays << "static const char* const " << id << "[] = {";
    for (size_t i = 0; i < v.size(); ++i) arrays << (i ? ", " : "") << Quote(v[i]);
    arrays << "};\n";
    table << "  m." << id << " = " << id << ";\n";
  };
  names("state_names", o.state_names);
  names("control_names", o.control_names);
  names("param_names", o.param_names);
  names("constant_names", o.constant_names);
  names("data_names", o.data_names);
  names("equation_names", o.equation_names);
  names("boundary_names", o.boundary_names);
  if (!o.constant_defaults.empty()) {
    arrays << "static const double constant_defaults[] = {";
    for (size_t i = 0; i < o.constant_defaults.size(); ++i) arrays << (i ? ", " : "") << Literal(o.constant_defaults[i]);
    arrays << "};\nstatic const int32_t constant_kinds[] = {";
    for (size_t i = 0; i < o.constant_kinds.size(); ++i) arrays << (i ? ", " : "") << o.constant_kinds[i];
    arrays << "};\n";
    table << "  m.constant_defaults = constant_defaults;\n  m.constant_kinds = constant_kinds;\n";
  }
  const int mode = o.control_mode == ControlMode::kNone         ? COSTATE_CONTROLS_NONE
                   : o.control_mode == ControlMode::kClosedForm ? COSTATE_CONTROLS_CLOSED_FORM
                                                                : COSTATE_CONTROLS_NEWTON;
  model << Header() << "// The model table: dimensions, names, sparsity patterns and evaluators.\n"
        << "#include <cstdint>\n\n#include \"costate_abi.h\"\n#include \"functions.h\"\n\nnamespace {\n"
        << arrays.str() << "\ncostate_model MakeModel() {\n  costate_model m{};\n"
        << "  m.abi_version = COSTATE_ABI_VERSION;\n  m.struct_size = sizeof(costate_model);\n"
        << "  m.name = " << Quote(o.name) << ";\n  m.hash = " << Quote(o.hash) << ";\n"
        << "  m.source_file = " << Quote(o.file) << ";\n  m.independent = " << Quote(o.independent) << ";\n"
        << "  m.n_states = " << o.n() << ";\n  m.n_controls = " << o.m() << ";\n  m.n_params = " << o.r()
        << ";\n  m.n_constants = " << o.c.size() << ";\n  m.n_data = " << o.d.size() << ";\n"
        << "  m.free_final = " << (o.free_final ? 1 : 0) << ";\n  m.z_initial = " << Literal(o.z_initial)
         << ";\n  m.z_final = " << Literal(o.z_final) << ";\n  m.control_mode = " << mode << ";\n"
        << "  m.domain_constant_given = " << (o.domain_constant >= 0 ? 1 : 0) << ";\n  m.domain_constant = "
        << std::max(o.domain_constant, 0) << ";\n"
        << table.str() << "  return m;\n}\n}  // namespace\n\n"
        << "extern \"C\" __attribute__((visibility(\"default\"))) const costate_model* costate_model_entry_v1(void) {\n"
        << "  static const costate_model model = MakeModel();\n  return &model;\n}\n";
  WriteFile("model.cpp", model.str());
  WriteFile("functions.h", Header() + "#pragma once\n#include <cstdint>\n#include \"costate_abi.h\"\n\n" + declarations_.str());
  WriteFile("costate_abi.h", kAbiHeaderText);

  std::ostringstream make;
  std::string make_header = Header();
  for (size_t pos = 0; (pos = make_header.find("// ", pos)) != std::string::npos;) make_header.replace(pos, 3, "# ");
  make << make_header << "# Builds the model plugin: make TARGET=lib.so\n"
       << "CXX ?= c++\nOPT ?= -O2\nTARGET ?= model.so\n"
       << "CXXFLAGS = -std=c++17 $(OPT) -fPIC -fvisibility=hidden -fno-math-errno\nSOURCES =";
  std::vector<std::string> sorted = sources_;
  std::sort(sorted.begin(), sorted.end());
  for (const auto& s : sorted) make << " \\\n  " << s;
  make << "\nOBJECTS = $(SOURCES:.cpp=.o)\n\n$(TARGET): $(OBJECTS)\n\t$(CXX) -shared -o $@ $(OBJECTS)\n\n"
       << "%.o: %.cpp costate_abi.h functions.h\n\t$(CXX) $(CXXFLAGS) -c $< -o $@\n";
  WriteFile("Makefile", make.str());

  GeneratedSources out;
  out.model_name = o.name;
  out.hash = o.hash;
  out.files = files_;
  return out;
}

}  // namespace costate::symbolic
