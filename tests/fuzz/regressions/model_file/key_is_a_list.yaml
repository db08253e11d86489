name: m
domain: [0, 1]
states: [x]
controls: [u]
dynamics: {ode: {x: u}}
cost: {lagrange: u^2}
? [a, b]
: 1
