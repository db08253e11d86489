#!/usr/bin/python3
"""Model file of a planar chain of N pendulums in natural coordinates (bench/chain_generation.py).

Each link i = 1..N is a point mass m at p_i = (x_i, y_i), y downward, hanging from p_{i-1}
(p_0 = the fixed pivot at the origin). Its rod length is kept by its own penalty-stabilised
constraint Phi_i = |p_i - p_{i-1}|^2 - L^2 (the formulation of examples/pendulum_natural.yaml,
method.md section 1):

    m p_i'' + grad_{p_i} Phi_i pen_i + grad_{p_i} Phi_{i+1} pen_{i+1} = m g e_y + F_i,
    pen_i = alpha (Phi_i'' + 2 xi w Phi_i' + w^2 Phi_i),

written as 4N implicit residuals (kinematics x_i' = vx_i, y_i' = vy_i, then the two force balances
of each mass). A torque tau at the first joint does the virtual work tau d(theta_1),
theta_1 = atan2(x_1, y_1), i.e. the force tau (y_1, -x_1) / L^2 on the first mass. The task: from
hanging at rest, swing so that the tip rises (final cost 10 y_N) and end at rest, with
integral tau^2 / 2 and |tau| <= tau_max (cosine-log barrier). 4N states, 1 control. The final end
leaves the link angles and the rods' own length modes free (see _task): fixing every velocity there,
as this file once did, over-determines the problem and the generator now refuses it. From the
default guess (hanging at rest, a symmetric stationary point) the Newton matrix is still singular:
the bench times generation and compilation only.

The same chain through the `lagrangian:` section (chain_model_lagrangian: kinetic and potential
energy, the torque's generalised forces and the N constraints; the generator derives the
residuals above) is the second form the bench times.

    /usr/bin/python3 bench/chain_model.py 5 > chain5.yaml
    /usr/bin/python3 bench/chain_model.py 5 lagrangian > chain5_lagrangian.yaml
"""
import sys


def chain_model(n):
    if n < 1:
        raise ValueError("a chain needs at least one link")
    xs = [f"x{i}" for i in range(1, n + 1)]
    ys = [f"y{i}" for i in range(1, n + 1)]
    vxs = [f"vx{i}" for i in range(1, n + 1)]
    vys = [f"vy{i}" for i in range(1, n + 1)]

    def prev(names, i, zero="0"):
        return names[i - 1] if i > 0 else zero

    out = []
    out.append(f"# A planar chain of {n} pendulum(s) in natural coordinates, {4 * n} states")
    out.append("# (written by bench/chain_model.py; see its docstring for the equations).")
    out.append(f"name: chain{n}")
    out.append("independent: t")
    out.append("domain: [0, 3]")
    out.append("constants: {L: 1, g: 9.81, m: 1, alpha: 1e3, xi: 1, w: 10}")
    states = []
    for i in range(n):
        states += [xs[i], ys[i]]
    for i in range(n):
        states += [vxs[i], vys[i]]
    out.append("states: [" + ", ".join(states) + "]")
    out.append("controls: [tau]")
    out.append("definitions:")
    for i in range(n):
        k = i + 1
        dx = f"({xs[i]} - {prev(xs, i)})" if i > 0 else xs[i]
        dy = f"({ys[i]} - {prev(ys, i)})" if i > 0 else ys[i]
        dvx = f"({vxs[i]} - {prev(vxs, i)})" if i > 0 else vxs[i]
        dvy = f"({vys[i]} - {prev(vys, i)})" if i > 0 else vys[i]
        dax = f"(der({vxs[i]}) - der({prev(vxs, i)}))" if i > 0 else f"der({vxs[i]})"
        day = f"(der({vys[i]}) - der({prev(vys, i)}))" if i > 0 else f"der({vys[i]})"
        out.append(f"  Phi{k}: {dx}^2 + {dy}^2 - L^2")
        out.append(f"  dPhi{k}: 2*({dx}*{dvx} + {dy}*{dvy})")
        out.append(f"  ddPhi{k}: 2*({dvx}^2 + {dvy}^2) + 2*({dx}*{dax} + {dy}*{day})")
        out.append(f"  pen{k}: alpha*(ddPhi{k} + 2*xi*w*dPhi{k} + w^2*Phi{k})")
    out.append("dynamics:")
    out.append("  implicit:")
    for i in range(n):
        out.append(f"    - der({xs[i]}) - {vxs[i]}")
        out.append(f"    - der({ys[i]}) - {vys[i]}")
    for i in range(n):
        k = i + 1
        dx = f"({xs[i]} - {prev(xs, i)})" if i > 0 else xs[i]
        dy = f"({ys[i]} - {prev(ys, i)})" if i > 0 else ys[i]
        fx = f"m*der({vxs[i]}) + 2*{dx}*pen{k}"
        fy = f"m*der({vys[i]}) + 2*{dy}*pen{k}"
        if i + 1 < n:  # the next link pulls back on this mass
            fx += f" - 2*({xs[i + 1]} - {xs[i]})*pen{k + 1}"
            fy += f" - 2*({ys[i + 1]} - {ys[i]})*pen{k + 1}"
        fy += " - m*g"
        if i == 0:
            fx += f" - tau*{ys[0]}/L^2"
            fy += f" + tau*{xs[0]}/L^2"
        out.append(f"    - {fx}")
        out.append(f"    - {fy}")
    out.extend(_task(n, xs, ys, vxs, vys, lagrangian=False))
    return "\n".join(out) + "\n"


def _task(n, xs, ys, vxs, vys, lagrangian):
    """Cost, boundary conditions, bound and mesh: the same problem in both forms. The final end is at
    rest with the link angles th_i free; the rods' lengths and rates there are free too (offsets mu_i,
    nu_i along the constraint gradients, docs/model-format.md "Independent coordinates"): fixing them
    as well over-determines the problem, the penalty deciding them from the initial end."""
    out = []
    out.append(f"cost: {{lagrange: tau^2/2, final: 10*{ys[-1]}}}")
    out.append("boundary:")
    init = [f"{xs[i]}: 0" for i in range(n)] + [f"{ys[i]}: {i + 1}*L" for i in range(n)]
    init += [f"{vxs[i]}: 0" for i in range(n)] + [f"{vys[i]}: 0" for i in range(n)]
    out.append("  initial: {" + ", ".join(init) + "}")
    if lagrangian:  # the generator writes the map of the hand form below
        out.append("  final: {" + ", ".join(f"w{i}: 0" for i in range(1, n + 1)) + "}")
    else:
        params = [f"th{i}: 0.5" for i in range(1, n + 1)] + [f"{p}{i}: 0" for p in ("mu", "nu") for i in range(1, n + 1)]
        out.append("  parameters: {" + ", ".join(params) + "}")
        out.append("  final:")
        for i in range(1, n + 1):  # grad Phi_i = 2 d_i at p_i, -2 d_i at p_{i-1}; d_i = L (sin, cos)(th_i)
            for name, pos, f in (("x", True, "sin"), ("y", True, "cos"), ("vx", False, "sin"), ("vy", False, "cos")):
                base = " + ".join(f"L*{f}(th{j})" for j in range(1, i + 1)) if pos else "0"
                off = "mu" if pos else "nu"
                term = f" + 2*{off}{i}*L*{f}(th{i})" + (f" - 2*{off}{i + 1}*L*{f}(th{i + 1})" if i < n else "")
                out.append(f"    {name}{i}: {base}{term}")
    out.append("controls_bounds: {tau: {min: -5, max: 5, penalty: cos_log, epsilon: 1e-3, tolerance: 1e-2}}")
    out.append("mesh: {intervals: 200}")
    return out


def chain_model_lagrangian(n):
    """The chain of chain_model(n) through `lagrangian:`: T = sum m |v_i|^2 / 2, V = -sum m g y_i,
    the torque's force (tau y_1, -tau x_1) / L^2 on the first mass and Phi_i = |p_i - p_{i-1}|^2 - L^2."""
    if n < 1:
        raise ValueError("a chain needs at least one link")
    xs = [f"x{i}" for i in range(1, n + 1)]
    ys = [f"y{i}" for i in range(1, n + 1)]
    vxs = [f"vx{i}" for i in range(1, n + 1)]
    vys = [f"vy{i}" for i in range(1, n + 1)]
    out = []
    out.append(f"# A planar chain of {n} pendulum(s) in natural coordinates through lagrangian:, {4 * n} states")
    out.append("# (written by bench/chain_model.py; the same system as its hand-written form).")
    out.append(f"name: chain{n}_lagrangian")
    out.append("independent: t")
    out.append("domain: [0, 3]")
    out.append("constants: {L: 1, g: 9.81, m: 1, alpha: 1e3, xi: 1, w: 10}")
    states = []
    for i in range(n):
        states += [xs[i], ys[i]]
    for i in range(n):
        states += [vxs[i], vys[i]]
    out.append("states: [" + ", ".join(states) + "]")
    out.append("controls: [tau]")
    out.append("lagrangian:")
    out.append("  coordinates: {" + ", ".join(f"{xs[i]}: {vxs[i]}, {ys[i]}: {vys[i]}" for i in range(n)) + "}")
    out.append("  kinetic: m*(" + " + ".join(f"{vxs[i]}^2 + {vys[i]}^2" for i in range(n)) + ")/2")
    out.append("  potential: -m*g*(" + " + ".join(ys) + ")")
    out.append(f"  forces: {{{xs[0]}: tau*{ys[0]}/L^2, {ys[0]}: -tau*{xs[0]}/L^2}}")
    out.append("  constraints:")
    for i in range(n):
        dx = f"({xs[i]} - {xs[i - 1]})" if i > 0 else xs[i]
        dy = f"({ys[i]} - {ys[i - 1]})" if i > 0 else ys[i]
        out.append(f"    - {dx}^2 + {dy}^2 - L^2")
    out.append("  independent:")  # the absolute link angles
    out.append("    coordinates: {" + ", ".join(f"th{i}: w{i}" for i in range(1, n + 1)) + "}")
    out.append("    positions: {" + ", ".join(
        f"{xs[i]}: " + " + ".join(f"L*sin(th{j})" for j in range(1, i + 2)) + f", {ys[i]}: " +
        " + ".join(f"L*cos(th{j})" for j in range(1, i + 2)) for i in range(n)) + "}")
    out.extend(_task(n, xs, ys, vxs, vys, lagrangian=True))
    return "\n".join(out) + "\n"


FORMS = {"hand": chain_model, "lagrangian": chain_model_lagrangian}

if __name__ == "__main__":
    if len(sys.argv) not in (2, 3) or (len(sys.argv) == 3 and sys.argv[2] not in FORMS):
        sys.exit("usage: chain_model.py N [hand|lagrangian]")
    sys.stdout.write(FORMS[sys.argv[2] if len(sys.argv) == 3 else "hand"](int(sys.argv[1])))
