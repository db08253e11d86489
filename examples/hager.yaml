# Hager's test problem: a cost with a state-control cross term and a free final state.
#
#   minimize   J = integral_0^1 (u^2 + x u + 5 x^2 / 4) dt
#   subject to x' = x / 2 + u,   x(0) = 1,   x(1) free.
#
# Source: a test problem of the kind W. W. Hager uses for Runge-Kutta discretisations of optimal
# control (Numer. Math. 87, 2000), often quoted as "Hager's problem". Solution by the Riccati
# equation V = P(t) x^2: P(t) = tanh(1 - t), x = cosh(1 - t) / cosh(1),
# u = -(tanh(1 - t) + 1/2) x (checked by substitution and by a scipy integration).
# Known optimum: J* = P(0) = tanh(1) = 0.761594155956.
# costate solve (100 intervals): J = 0.7615977, x(1) = 0.64805 (exact 1/cosh(1) = 0.64805).
name: hager
independent: t
domain: [0, 1]
states: [x]
controls: [u]
dynamics:
  ode: {x: x/2 + u}
cost: {lagrange: u^2 + x*u + 5*x^2/4}
boundary:
  initial: {x: 1}
mesh: {intervals: 100}
