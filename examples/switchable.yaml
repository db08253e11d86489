# A switchable boundary condition: the initial state is fixed or free depending on a constant.
#
#   minimize   J = integral_0^1 (x^2 + u^2) / 2 dt
#   subject to x' = u,  x(1) = 2,  x(0) = 1 when fix_x0 = 1 (the default), x(0) free when fix_x0 = 0.
#
# The switch is a run-time constant (kind COSTATE_CONSTANT_SWITCH): the boundary row is
# fix_x0 (rho - 1) - (1 - fix_x0) lambda_x(0) with the same unknowns in both cases, so one plugin
# solves both problems.
#
# Source: Euler-Lagrange x'' = x (a textbook exercise). Known optima:
#   fixed (fix_x0 = 1): x = cosh t + B sinh t, B = (2 - cosh 1)/sinh 1, J* = 1.58075195727;
#   free  (fix_x0 = 0): lambda(0) = 0, x = 2 cosh t / cosh 1,             J* = 2 tanh 1 = 1.52318831191.
# costate solve (100 intervals): J = 1.5807555 fixed; with --set fix_x0=0: J = 1.5231953, x(0) = 1.29610.
name: switchable
independent: t
domain: [0, 1]
states: [x]
controls: [u]
dynamics:
  ode: {x: u}
cost: {lagrange: (x^2 + u^2)/2}
boundary:
  initial: {x: {value: 1, switch: fix_x0}}
  final: {x: 2}
mesh: {intervals: 100}
