// Bad model files and the exact messages a user sees ("FILE:LINE:COL: error: MESSAGE").
//
// Each case writes a small model to a temporary file, parses and derives it (ParseModel +
// DeriveConditions, or ReadSettings for the solve settings) and compares what() of the ModelError
// with the full expected text, the file name, line and column included.
#include <catch2/catch.hpp>

#include "test_support.hpp"

using namespace costate::symbolic;
using namespace costate::symbolic::test;

namespace {

// The what() of the ModelError thrown by parsing and deriving `text`, or "" if none is thrown.
std::string ModelErrorOf(const TempDir& dir, const std::string& text, std::string* path_out) {
  const std::string path = dir.Write("model.yaml", text);
  *path_out = path;
  try {
    Ocp o = ParseModel(path);
    DeriveConditions(o);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

std::string SettingsErrorOf(const TempDir& dir, const std::string& text, std::string* path_out) {
  const std::string path = dir.Write("model.yaml", text);
  *path_out = path;
  try {
    ReadSettings(path);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

// `where_and_message` is "LINE:COL: error: MESSAGE" (or ": error: MESSAGE" without a position).
#define CHECK_MODEL_ERROR(text, where_and_message)                 \
  do {                                                             \
    TempDir dir_;                                                  \
    std::string path_;                                             \
    const std::string got_ = ModelErrorOf(dir_, (text), &path_);   \
    const std::string suffix_ = (where_and_message);               \
    CHECK(got_ == path_ + (suffix_[0] == ':' ? "" : ":") + suffix_); \
  } while (0)

#define CHECK_SETTINGS_ERROR(text, where_and_message)               \
  do {                                                              \
    TempDir dir_;                                                   \
    std::string path_;                                              \
    const std::string got_ = SettingsErrorOf(dir_, (text), &path_); \
    CHECK(got_ == path_ + ":" + (where_and_message));               \
  } while (0)

// A valid model; cases replace one part of it.
const std::string kHead = "name: m\ndomain: [0, 1]\nstates: [x]\ncontrols: [u]\n";
const std::string kOde = "dynamics: {ode: {x: u}}\n";
const std::string kCost = "cost: {lagrange: u^2}\n";

}  // namespace

TEST_CASE("the valid base model has no error", "[symbolic]") {
  TempDir dir;
  std::string path;
  CHECK(ModelErrorOf(dir, kHead + kOde + kCost, &path).empty());
}

TEST_CASE("error: YAML syntax", "[symbolic]") {
  CHECK_MODEL_ERROR("name: m\ndomain: [0, 1\nstates: [x]\n",
                    "3:7: error: YAML syntax error: end of sequence flow not found");
  CHECK_MODEL_ERROR("name: m\ndomain: [0, 1]\nstates: [x]\n\tcontrols: [u]\n",
                    "4:2: error: YAML syntax error: end of map not found");
}

TEST_CASE("error: the file is not a mapping of sections", "[symbolic]") {
  CHECK_MODEL_ERROR("- a\n- b\n", "1:1: error: a model file must be a YAML mapping of sections (name:, states:, ...)");
  CHECK_MODEL_ERROR("", ": error: a model file must be a YAML mapping of sections (name:, states:, ...)");
  // The settings are read first by `costate solve`: the same words, not yaml-cpp's.
  CHECK_SETTINGS_ERROR("just a scalar\n", "1:1: error: a model file must be a YAML mapping of sections (name:, states:, ...)");
}

TEST_CASE("error: YAML nodes of another kind than expected (found by fuzzing)", "[symbolic]") {
  CHECK_SETTINGS_ERROR(kHead + kOde + kCost + "continuation:\n  - blend: {u_weight: {from: 1, to: 2, geometric: urue}}\n",
                       "8:51: error: 'geometric' must be true or false");
  // A key that is a list: yaml-cpp's conversion error becomes a model error at its position.
  TempDir dir;
  std::string path;
  const std::string got = ModelErrorOf(dir, kHead + kOde + kCost + "? [a, b]\n: 1\n", &path);
  CHECK_THAT(got, Catch::StartsWith(path + ":") && Catch::Contains(": error: "));
}

TEST_CASE("error: binary bytes are not a model file", "[symbolic]") {
  const std::string binary = std::string("name: m\nab\x01\x02") + std::string(1, '\0') + "\xff\xfe";  // NUL: offset 12
  const std::string message = "2:5: error: the model file is not text (a NUL byte at offset 12): a model file is YAML, see docs/model-format.md";
  CHECK_MODEL_ERROR(binary, message);
  CHECK_SETTINGS_ERROR(binary, message);
}

TEST_CASE("error: unknown symbol, with did-you-mean", "[symbolic]") {
  CHECK_MODEL_ERROR(
      "name: m\ndomain: [0, 1]\nconstants: {mass: 2}\nstates: [x]\ncontrols: [u]\ndynamics: {ode: {x: u/mas}}\n" + kCost,
      "6:21: error: unknown symbol 'mas' in the equation of 'x' (did you mean 'mass'?)");
  // A state in a boundary value (boundary values see constants and parameters only).
  CHECK_MODEL_ERROR(
      "name: m\ndomain: [0, 1]\nstates: [x, y]\ncontrols: [u]\ndynamics: {ode: {x: u, y: x}}\n" + kCost +
          "boundary: {initial: {x: 0, y: x}}\n",
      "7:31: error: unknown symbol 'x' in the initial value of 'y'");
  // The free final value is not a symbol of the guess.
  CHECK_MODEL_ERROR("name: m\ndomain: [0, {free: T, guess: 2}]\nstates: [x]\ncontrols: [u]\n" + kOde + kCost +
                        "guess: {states: {x: t/T}}\n",
                    "7:21: error: unknown symbol 'T' in the guess of 'x' (did you mean 't'?)");
}

TEST_CASE("error: expression syntax", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + "dynamics: {ode: {x: 2*(u + }}\n" + kCost,
                    "5:21: error: cannot parse the equation of 'x': unexpected token, got: EOF");
  CHECK_MODEL_ERROR(kHead + "dynamics: {ode: {x: 2u}}\n" + kCost,
                    "5:21: error: cannot parse the equation of 'x': expected EOF, got: \"u\"");
  CHECK_MODEL_ERROR(kHead + "dynamics: {ode: {x: sqr(u)}}\n" + kCost,
                    "5:21: error: cannot parse the equation of 'x': no function \"sqr\" with 1 arguments");
  CHECK_MODEL_ERROR(kHead + "dynamics: {ode: {x: }}\n" + kCost, "5:21: error: the equation of 'x' must be an expression");
}

TEST_CASE("error: residual not linear in der()", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + "dynamics:\n  implicit:\n    - der(x)^2 - u\n" + kCost,
                    "7:7: error: residual 'dynamics 1 (line 7)' is not linear in der(x): the dynamics must be "
                    "A(x) der(x) + b(x, u) = 0");
}

TEST_CASE("error: the coefficient of der() depends on a control", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + "dynamics:\n  implicit:\n    - u*der(x) - 1\n" + kCost,
                    "7:7: error: the coefficient of der(x) in residual 'dynamics 1 (line 7)' depends on a control: "
                    "A may depend on the states only");
}

TEST_CASE("error: the coefficient of der() depends on the independent variable or on data", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + "dynamics:\n  implicit:\n    - (1 + t)*der(x) - u\n" + kCost,
                    "7:7: error: the coefficient of der(x) in residual 'dynamics 1 (line 7)' depends on the independent "
                    "variable 't': A may depend on the states only (divide the residual by that factor)");
  CHECK_MODEL_ERROR("name: m\ndomain: [0, 1]\ndata: [kappa]\nstates: [x]\ncontrols: [u]\ndynamics:\n  implicit:\n"
                    "    - (2 + kappa(t))*der(x) - u\n" + kCost,
                    "8:7: error: the coefficient of der(x) in residual 'dynamics 1 (line 8)' depends on data function "
                    "'kappa': A may depend on the states only (divide the residual by that factor)");
}

TEST_CASE("error: duplicate name", "[symbolic]") {
  CHECK_MODEL_ERROR("name: m\ndomain: [0, 1]\nconstants: {x: 1}\nstates: [x]\ncontrols: [u]\n" + kOde + kCost,
                    "4:10: error: duplicate name 'x': already declared as a constant on line 3");
  CHECK_MODEL_ERROR("name: m\ndomain: [0, 1]\nstates: [x, v, x]\ncontrols: [u]\ndynamics: {ode: {x: u, v: u}}\n" + kCost,
                    "3:16: error: duplicate name 'x': already declared as a state on line 3");
}

TEST_CASE("error: reserved names", "[symbolic]") {
  CHECK_MODEL_ERROR("name: m\ndomain: [0, 1]\nstates: [lambda_x]\ncontrols: [u]\ndynamics: {ode: {lambda_x: u}}\n" + kCost,
                    "3:10: error: 'lambda_x': names starting with 'lambda_' are reserved for costates");
  CHECK_MODEL_ERROR("name: m\ndomain: [0, 1]\nconstants: {sin: 1}\nstates: [x]\ncontrols: [u]\n" + kOde + kCost,
                    "3:13: error: 'sin' is reserved and cannot name a constant");
}

TEST_CASE("error: missing section", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + kCost, "1:1: error: missing section 'dynamics'");
  CHECK_MODEL_ERROR(kHead + kOde, "1:1: error: missing section 'cost' (lagrange:, initial:, final:)");
  CHECK_MODEL_ERROR("name: m\nstates: [x]\n" + kOde + kCost, "1:1: error: missing section 'domain'");
}

TEST_CASE("error: wrong number of implicit residuals", "[symbolic]") {
  CHECK_MODEL_ERROR("name: m\ndomain: [0, 1]\nstates: [x, y]\ncontrols: [u]\ndynamics:\n  implicit:\n    - der(x) - u\n" +
                        kCost,
                    "7:5: error: 'implicit' has 1 residuals but the model has 2 states");
}

TEST_CASE("error: ode for a non-state, and a state without an equation", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + "dynamics:\n  ode:\n    x: u\n    xx: u\n" + kCost,
                    "8:5: error: 'xx' in 'ode' is not a state (did you mean 'x'?)");
  CHECK_MODEL_ERROR("name: m\ndomain: [0, 1]\nstates: [x, y]\ncontrols: [u]\n" + kOde + kCost,
                    "5:17: error: state 'y' has no equation in 'ode'");
  CHECK_MODEL_ERROR(kHead + "dynamics: {ode: {x: u, x: 2*u}}\n" + kCost,
                    "5:24: error: state 'x' has two equations in 'ode'");
}

TEST_CASE("error: unknown penalty family", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "controls_bounds: {u: {min: -1, max: 1, penalty: coslog}}\n",
                    "7:49: error: unknown penalty family 'coslog' for a control bound (did you mean 'cos_log'?) "
                    "(known: cos_log, quadratic)");
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "constraints: {c: {expr: x - 1, penalty: barrier}}\n",
                    "7:41: error: unknown penalty family 'barrier' for a path constraint (known: exterior, log_barrier)");
}

TEST_CASE("error: the smoothing of a penalty", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "constraints: {c: {expr: x - 1, smoothing: 0}}\n",
                    "7:43: error: smoothing must be positive");
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "constraints: {c: {expr: x - 1, penalty: log_barrier, smoothing: 0.5}}\n",
                    "7:65: error: smoothing is an option of the exterior penalty, not of log_barrier");
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "constraints: {c: {expr: x - 1, smooth: 0.5}}\n",
                    "7:32: error: unknown key 'smooth' in constraint 'c'");
}

TEST_CASE("error: unknown section, with a suggestion", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "boundry: {initial: {x: 0}}\n",
                    "7:1: error: unknown section 'boundry' (did you mean 'boundary'?)");
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "boundary: {inital: {x: 0}}\n",
                    "7:12: error: unknown key 'inital' in 'boundary' (did you mean 'initial'?)");
  CHECK_MODEL_ERROR(kHead + kOde + "cost: {lagrange: u^2, mayer: x}\n", "6:23: error: unknown cost term 'mayer'");
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "controls_bounds: {u: {min: -1, max: 1, epsilom: 1}}\n",
                    "7:40: error: unknown key 'epsilom' in the bound of 'u' (did you mean 'epsilon'?)");
}

TEST_CASE("error: control bound with min >= max", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "controls_bounds: {u: {min: 1, max: 1}}\n",
                    "7:22: error: the bound of 'u' has min >= max");
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "controls_bounds: {u: {min: -1, max: 1, tolerance: 1.5}}\n",
                    "7:51: error: tolerance must be in (0, 1)");
}

TEST_CASE("error: boundary map for a non-state", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "boundary:\n  initial: {x: 0}\n  final: {y: 1}\n",
                    "9:11: error: 'y' in 'final' is not a state (did you mean 'x'?)");
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "boundary: {cyclic: [z]}\n",
                    "7:21: error: 'z' in 'cyclic' is not a state (did you mean 'x'?)");
}

TEST_CASE("error: a cyclic state that is also fixed", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "boundary:\n  cyclic: [x]\n  initial: {x: 0}\n",
                    "9:13: error: state 'x' is cyclic and cannot also be given at the initial end");
}

TEST_CASE("error: der() of an expression containing a control", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + "dynamics:\n  implicit:\n    - der(x + u) - u\n" + kCost,
                    "7:7: error: der() of an expression containing the control 'u' in implicit residual 1: the "
                    "dynamics must be linear in the derivatives");
}

TEST_CASE("error: nested der()", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + "dynamics:\n  implicit:\n    - der(der(x)) - u\n" + kCost,
                    "7:7: error: nested der() in implicit residual 1: second derivatives are not allowed; introduce "
                    "a state for the rate");
}

TEST_CASE("error: der() where no rate is allowed", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + kOde + "cost: {lagrange: der(x)^2}\n", "6:18: error: the Lagrange cost cannot contain der()");
}

TEST_CASE("error: data function called with the wrong argument", "[symbolic]") {
  CHECK_MODEL_ERROR("name: m\ndomain: [0, 1]\ndata: [kappa]\nstates: [x]\ncontrols: [u]\ndynamics: {ode: {x: kappa(2*t) + u}}\n" +
                        kCost,
                    "6:21: error: data function 'kappa' must be called with the independent variable, as kappa(t), "
                    "in the equation of 'x'");
}

TEST_CASE("error: unused boundary parameter", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "boundary:\n  parameters: [phi]\n  initial: {x: 0}\n",
                    "8:16: error: boundary parameter 'phi' appears in no boundary map");
}

TEST_CASE("error: residual with no der()", "[symbolic]") {
  CHECK_MODEL_ERROR("name: m\ndomain: [0, 1]\nstates: [x, y]\ncontrols: [u]\ndynamics:\n  implicit:\n    - der(x) - u\n    - y - x\n" +
                        kCost,
                    "8:7: error: residual 'dynamics 2 (line 8)' contains no der(): algebraic equations (index-1 DAEs) "
                    "are not supported yet");
}

TEST_CASE("error: non-differentiable functions", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + "dynamics: {ode: {x: abs(u)}}\n" + kCost,
                    "5:21: error: 'abs' is not differentiable; use the regularised rabs(x, h) in the equation of 'x'");
  CHECK_MODEL_ERROR(kHead + "dynamics: {ode: {x: step(x)*u}}\n" + kCost,
                    "5:21: error: 'step' is not differentiable; use the regularised rsign(x, h) in the equation of 'x'");
}

TEST_CASE("error: endpoint cost with a control", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + kOde + "cost: {lagrange: u^2, final: u*x}\n",
                    "6:30: error: the final cost depends on the control 'u'");
}

TEST_CASE("error: domain and free final value", "[symbolic]") {
  CHECK_MODEL_ERROR("name: m\ndomain: [1, 0]\nstates: [x]\ncontrols: [u]\n" + kOde + kCost,
                    "2:9: error: the domain must have final > initial");
  CHECK_MODEL_ERROR("name: m\ndomain: [0, {free: T}]\nstates: [x]\ncontrols: [u]\n" + kOde + kCost,
                    "2:13: error: the free final value 'T' needs a guess: {free: T, guess: VALUE}");
}

TEST_CASE("error: constants are numbers", "[symbolic]") {
  CHECK_MODEL_ERROR("name: m\ndomain: [0, 1]\nconstants: {g: 9.81 m/s^2}\nstates: [x]\ncontrols: [u]\n" + kOde + kCost,
                    "3:16: error: constant 'g' must be a number, got '9.81 m/s^2'");
}

TEST_CASE("error: guess of an unknown state, malformed switch", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "guess: {states: {y: 1}}\n",
                    "7:18: error: 'y' in 'guess: states' is not one of the states (did you mean 'x'?)");
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "boundary: {initial: {x: {value: 1}}}\n",
                    "7:25: error: a switchable condition is written {value: EXPR, switch: NAME, default: fixed|free}");
}

TEST_CASE("error: solve settings (mesh, continuation)", "[symbolic]") {
  CHECK_SETTINGS_ERROR(kHead + kOde + kCost + "mesh: {interval: 10}\n",
                       "7:8: error: unknown key 'interval' in 'mesh' (did you mean 'intervals'?)");
  CHECK_SETTINGS_ERROR(kHead + kOde + kCost + "mesh: {intervals: -5}\n", "7:19: error: mesh intervals must be a positive integer");
  CHECK_SETTINGS_ERROR(kHead + kOde + kCost + "mesh:\n  segments:\n    - {to: 0.5, intervals: 10}\n    - {to: 0.4, intervals: 10}\n",
                       "10:12: error: mesh segments must have increasing 'to'");
  CHECK_SETTINGS_ERROR(kHead + kOde + kCost + "continuation:\n  - name: a\n    blend: {u: {from: 0, to: 1, geometric: true}}\n",
                       "9:16: error: a geometric blend needs positive values");
  CHECK_SETTINGS_ERROR(kHead + kOde + kCost + "continuation:\n  - name: a\n    step: 0\n    blend: {u: [0, 1]}\n",
                       "9:11: error: a phase's step (its first step in s) must be in (0, 1]");
}

// ---- messages that were missing or misleading (found by these tests, fixed in symbolic/) ----

TEST_CASE("error: a continuation blend of an unknown constant", "[symbolic]") {
  // Neither ParseModel nor ReadSettings checks blend names against the constants: a typo in a
  // constant name silently blends nothing.
  const std::string text = kHead + kOde + kCost + "controls_bounds: {u: {min: -1, max: 1}}\n" +
                           "continuation:\n  - {name: a, blend: {u_epsilom: [1, 2]}}\n";
  CHECK_MODEL_ERROR(text, "9:23: error: unknown constant 'u_epsilom' in the blend of continuation phase 'a' "
                          "(did you mean 'u_epsilon'?)");
}

TEST_CASE("error: a section given twice", "[symbolic]") {
  // yaml-cpp keeps duplicate keys; the reader takes one of them silently.
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "cost: {lagrange: u^4}\n",
                    "7:1: error: duplicate section 'cost' (first on line 6)");
}

TEST_CASE("error: min >= max for bounds written with constants", "[symbolic]") {
  // The check only runs when both bounds are numbers; with constants it can use their defaults.
  CHECK_MODEL_ERROR("name: m\ndomain: [0, 1]\nconstants: {umax: 1}\nstates: [x]\ncontrols: [u]\n" + kOde + kCost +
                        "controls_bounds: {u: {min: umax, max: -umax}}\n",
                    "8:22: error: the bound of 'u' has min >= max");
}

TEST_CASE("error: a complex number in the model is a ModelError with a position", "[symbolic]") {
  // Today it is accepted by ParseModel and only BuildPlugin fails, with a BuildError that names no line.
  CHECK_MODEL_ERROR(kHead + "dynamics: {ode: {x: u*sqrt(-1)}}\n" + kCost,
                    "5:21: error: the equation of 'x' is complex (sqrt or log of a negative number?)");
}

TEST_CASE("error: min()/max() are reserved but not explained", "[symbolic]") {
  CHECK_MODEL_ERROR(kHead + "dynamics: {ode: {x: max(u, 0)}}\n" + kCost,
                    "5:21: error: 'max' is not differentiable; use the regularised rmax(a, b, h) in the equation of 'x'");
}

TEST_CASE("error: two bounds on one control", "[symbolic]") {
  // Today: "duplicate name 'u_epsilon': already declared as a generated constant" (the generated
  // constant is declared before the two-bounds check runs).
  CHECK_MODEL_ERROR(kHead + kOde + kCost + "controls_bounds: {u: {min: -1, max: 1}, u: {min: -2, max: 2}}\n",
                    "7:41: error: control 'u' has two bounds");
}

TEST_CASE("error: grammar of 'already declared as a independent variable'", "[symbolic]") {
  CHECK_MODEL_ERROR("name: m\ndomain: [0, 1]\nconstants: {t: 1}\nstates: [x]\ncontrols: [u]\n" + kOde + kCost,
                    "3:13: error: duplicate name 't': already declared as an independent variable on line 1");
}

TEST_CASE("error: an equation for the free final value in 'ode'", "[symbolic]") {
  // Today: "'T' in 'ode' is not a state (did you mean 'x'?)", although T is listed as a state.
  CHECK_MODEL_ERROR("name: m\ndomain: [0, {free: T, guess: 1}]\nstates: [x]\ncontrols: [u]\ndynamics: {ode: {x: u, T: 0}}\n" +
                        kCost,
                    "5:24: error: 'T' is the free final value: its equation T' = 0 is implied; remove it from 'ode'");
}

TEST_CASE("error: a data function in a boundary value", "[symbolic]") {
  // Today: "must be called with the independent variable, as kappa(t)" -- but kappa(t) is then
  // an unknown symbol 't' there: boundary values cannot use data functions at all.
  CHECK_MODEL_ERROR("name: m\ndomain: [0, 1]\ndata: [kappa]\nstates: [x]\ncontrols: [u]\n" + kOde + kCost +
                        "boundary: {initial: {x: kappa(0)}}\n",
                    "8:25: error: data function 'kappa' cannot be used in the initial value of 'x' (boundary values "
                    "see constants and boundary parameters only)");
}

// ---- independent coordinates of a constrained `lagrangian:` (docs/model-format.md) ----

// A pendulum in natural coordinates; cases append its boundary section and change `independent:`.
std::string Pendulum(const std::string& independent) {
  return "name: m\ndomain: [0, 1]\nconstants: {L: 1}\nstates: [x, y, vx, vy]\ncontrols: [u]\n"
         "lagrangian:\n"
         "  coordinates: {x: vx, y: vy}\n"
         "  kinetic: (vx^2 + vy^2)/2\n"
         "  forces: {x: u*y, y: -u*x}\n"
         "  constraints: [x^2 + y^2 - L^2]\n" +
         independent + "cost: {lagrange: u^2}\n";
}
const std::string kAngle = "  independent: {coordinates: [th], positions: {x: L*sin(th), y: L*cos(th)}}\n";

TEST_CASE("error: boundary conditions that fix a constraint mode at both ends", "[symbolic]") {
  // Every velocity fixed at both ends fixes the rate 2 (x vx + y vy) of the constraint twice: the
  // Newton matrix of such a problem is singular (a chain whose final conditions set every velocity).
  CHECK_MODEL_ERROR(Pendulum("") + "boundary: {initial: {x: 0, y: 1, vx: 0, vy: 0}, final: {vx: 0, vy: 0}}\n",
                    "12:56: error: the boundary conditions fix the rate of holonomic constraint 1 ('x^2 + y^2 - L^2') at "
                    "both ends: the penalty formulation keeps a constraint by a motion of its own that no control steers, "
                    "so one end determines it and the other over-determines the problem (the Newton matrix is singular). "
                    "Give that end in independent coordinates ('independent:' in 'lagrangian', docs/model-format.md), or "
                    "map it with free offsets along the constraint as examples/pendulum_natural.yaml does");
  // Both positions fixed at both ends fix the constraint's value twice.
  CHECK_MODEL_ERROR(Pendulum("") + "boundary: {initial: {x: 0, y: 1, vx: 0, vy: 0}, final: {x: 1, y: 0}}\n",
                    "12:56: error: the boundary conditions fix the value of holonomic constraint 1 ('x^2 + y^2 - L^2') at "
                    "both ends: the penalty formulation keeps a constraint by a motion of its own that no control steers, "
                    "so one end determines it and the other over-determines the problem (the Newton matrix is singular). "
                    "Give that end in independent coordinates ('independent:' in 'lagrangian', docs/model-format.md), or "
                    "map it with free offsets along the constraint as examples/pendulum_natural.yaml does");
  // A map with a free radius and rate leaves both modes free: no error.
  TempDir dir;
  std::string path;
  CHECK(ModelErrorOf(dir,
                     Pendulum("") + "boundary: {parameters: {r: 1, rd: 0}, initial: {x: 0, y: 1, vx: 0, vy: 0}, "
                                    "final: {x: 0, y: r, vx: 0, vy: rd}}\n",
                     &path)
            .empty());
}

TEST_CASE("error: independent coordinates that do not describe the mechanism", "[symbolic]") {
  CHECK_MODEL_ERROR(Pendulum("  independent: {coordinates: [th, ph], positions: {x: L*sin(th), y: L*cos(ph)}}\n"),
                    "11:30: error: 'independent' has 2 coordinate(s), but 2 generalised coordinates under 1 "
                    "constraint(s) have 1 degree(s) of freedom");
  CHECK_MODEL_ERROR(Pendulum("  independent: {coordinates: [th], positions: {x: L*sin(th), y: 2*L*cos(th)}}\n"),
                    "11:47: error: the positions do not satisfy holonomic constraint 1: it is 2.6077 at th = 0.37 "
                    "(constants at their defaults), not 0");
  CHECK_MODEL_ERROR(Pendulum("  independent: {coordinates: [th], positions: {x: L*sin(th)}}\n"),
                    "11:47: error: 'positions' gives no expression for the generalised coordinate 'y'");
  CHECK_MODEL_ERROR(Pendulum("  independent: {coordinates: [th], positions: {x: L*sin(th), z: 0}}\n"),
                    "11:62: error: 'z' in 'positions' is not a generalised coordinate (did you mean 'x' or 'y'?)");
  CHECK_MODEL_ERROR(Pendulum(kAngle) + "boundary: {initial: {th: 0, vx: 0}}\n",
                    "13:21: error: the initial end gives the independent coordinates and also the generalised rate 'vx': "
                    "give the mechanism's state one way");
  CHECK_MODEL_ERROR(Pendulum(kAngle) + "guess: {states: {th: t, x: 0}}\n",
                    "13:17: error: the guess gives the independent coordinates and also the generalised coordinate or "
                    "rate 'x': guess the mechanism's state one way");
}
