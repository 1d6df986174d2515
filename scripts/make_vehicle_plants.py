#!/usr/bin/env python3
"""Write the vehicle example plants of data/examples/ from Newton's equations.

  data/examples/half_car.toml             half car, 8 states, 2 road inputs, 2 actuators
  data/examples/half_car_seat_lags.toml   the half car with a driver seat and actuator lags, 12 states
  data/examples/full_car_lags.toml        full car (heave, pitch, roll, four wheels) with actuator
                                          lags, 18 states

Each equation of motion is written out row by row (Newton for each mass, Euler for the body's
pitch and roll) as a linear form in (x, w, u); A, B1, B2, C1, D12 are the coefficients of those
forms. The derivation is repeated in the comment at the top of each file. The tests
(test/cli/*_example_test.cc) rebuild the same plants in another way (mass, stiffness and damping
matrices and a change of coordinates) and compare.

Usage: scripts/make_vehicle_plants.py [OUTDIR]   (default: data/examples next to this script)
       scripts/make_vehicle_plants.py --check    exit 1 if a file in data/examples differs from
                                                 what this script writes (the open-loop pole
                                                 lines aside: they come from LAPACK)
Needs numpy (Debian: python3-numpy), used for the open-loop poles printed in the comments.
"""

import math
import os
import sys

import numpy as np

ALPHA = 21.0  # weight on the suspension deflections, as alpha in Eq. (5)
BETA = 42.0   # weight on the tyre deflections, as beta in Eq. (5)


class Forms:
    """Linear forms over the stacked vector (x, w, u): each form is a numpy row."""

    def __init__(self, nx, nw, nu):
        self.nx, self.nw, self.nu = nx, nw, nu

    def _unit(self, i):
        e = np.zeros(self.nx + self.nw + self.nu)
        e[i] = 1.0
        return e

    def x(self, i):
        return self._unit(i)

    def w(self, j):
        return self._unit(self.nx + j)

    def u(self, k):
        return self._unit(self.nx + self.nw + k)

    def split(self, rows):
        """(coefficients of x, of w, of u) of a list of forms."""
        m = np.array(rows)
        return (m[:, :self.nx], m[:, self.nx:self.nx + self.nw], m[:, self.nx + self.nw:])


def plant_from_forms(f, xdot, z):
    """A, B1, B2 from the state derivatives; C1, D12 from z (which must not depend on w)."""
    A, B1, B2 = f.split(xdot)
    C1, D11, D12 = f.split(z)
    assert not D11.any(), "z must not depend on w (the plant format has no D11)"
    return dict(A=A, B1=B1, B2=B2, C1=C1, D12=D12)


# --- the three plants --------------------------------------------------------------------------

HALF = dict(M=1200.0, I=2100.0, mf=100.0, mr=100.0, ks=20000.0, cs=1500.0, kt=190000.0, a=1.2, b=1.4)
SEAT = dict(mp=80.0, kp=8000.0, cp=500.0, xp=0.3, T=0.020)
FULL = dict(M=1500.0, Iy=2500.0, Ix=500.0, mu=40.0, ks=25000.0, cs=1500.0, kt=200000.0, a=1.2, b=1.5,
            t=1.5, T=0.020)


def half_car(seat_and_lags):
    p = HALF
    nx = 12 if seat_and_lags else 8
    f = Forms(nx, 2, 2)
    d_sf, d_sr, d_tf, d_tr, v_c, v_th, v_f, v_r = (f.x(i) for i in range(8))
    # Suspension deflection rates: the body's point over each axle moves z_c' +- (a or b) th'.
    rate_sf = v_c + p["a"] * v_th - v_f
    rate_sr = v_c - p["b"] * v_th - v_r
    if seat_and_lags:
        d_p, v_p, f_f, f_r = (f.x(i) for i in range(8, 12))
        act_f, act_r = f_f, f_r          # the actuators' forces are states
    else:
        act_f, act_r = f.u(0), f.u(1)    # the delayed commands are the forces
    # Force of each suspension on the body, upward (the wheel gets its negative).
    F_f = -p["ks"] * d_sf - p["cs"] * rate_sf + act_f
    F_r = -p["ks"] * d_sr - p["cs"] * rate_sr + act_r
    heave_force = F_f + F_r
    pitch_moment = p["a"] * F_f - p["b"] * F_r
    if seat_and_lags:
        s = SEAT
        rate_p = v_p - v_c - s["xp"] * v_th        # seat deflection rate
        F_p = s["kp"] * d_p + s["cp"] * rate_p     # force of the seat suspension on the body, upward
        heave_force = heave_force + F_p
        pitch_moment = pitch_moment + s["xp"] * F_p
    acc_c = heave_force / p["M"]
    acc_th = pitch_moment / p["I"]
    xdot = [
        rate_sf,
        rate_sr,
        v_f - f.w(0),                          # tyre deflection rate: wheel speed - road velocity
        v_r - f.w(1),
        acc_c,                                 # Newton, body heave
        acc_th,                                # Euler, body pitch (small angles)
        (-F_f - p["kt"] * d_tf) / p["mf"],     # Newton, front wheel
        (-F_r - p["kt"] * d_tr) / p["mr"],     # Newton, rear wheel
    ]
    z = [acc_c, acc_th, ALPHA * d_sf, ALPHA * d_sr, BETA * d_tf, BETA * d_tr]
    if seat_and_lags:
        acc_p = -F_p / s["mp"]
        xdot += [rate_p, acc_p,
                 (-f_f + f.u(0)) / s["T"],     # T f' = -f + u(t - tau)
                 (-f_r + f.u(1)) / s["T"]]
        z = [acc_p] + z
    return plant_from_forms(f, xdot, z)


def full_car():
    p = FULL
    f = Forms(18, 4, 4)
    xs = [p["a"], p["a"], -p["b"], -p["b"]]                 # FL, FR, RL, RR: ahead of the CoM
    ys = [p["t"] / 2, -p["t"] / 2, p["t"] / 2, -p["t"] / 2]  # left of the CoM
    d_s = [f.x(i) for i in range(4)]
    h, d_th, d_ph = f.x(4), f.x(5), f.x(6)
    v_c, v_th, v_ph = f.x(7), f.x(8), f.x(9)
    v_u = [f.x(10 + i) for i in range(4)]
    act = [f.x(14 + i) for i in range(4)]
    w = [f.w(i) for i in range(4)]
    # Velocities of the road plane under the car: the axle means fix heave and pitch, the mean of
    # the two cross-levels fixes roll; the warp w_FL - w_FR - w_RL + w_RR drops out of all three.
    w_front = (w[0] + w[1]) / 2
    w_rear = (w[2] + w[3]) / 2
    road_pitch_rate = (w_front - w_rear) / (p["a"] + p["b"])
    road_heave_rate = (p["b"] * w_front + p["a"] * w_rear) / (p["a"] + p["b"])
    road_roll_rate = ((w[0] - w[1]) + (w[2] - w[3])) / (2 * p["t"])
    F, d_t = [], []
    for i in range(4):
        rate_s = v_c + xs[i] * v_th + ys[i] * v_ph - v_u[i]
        F.append(-p["ks"] * d_s[i] - p["cs"] * rate_s + act[i])
        d_t.append(h + xs[i] * d_th + ys[i] * d_ph - d_s[i])   # tyre deflection (road plane)
    acc_c = sum(F) / p["M"]
    acc_th = sum(xs[i] * F[i] for i in range(4)) / p["Iy"]
    acc_ph = sum(ys[i] * F[i] for i in range(4)) / p["Ix"]
    xdot = [v_c + xs[i] * v_th + ys[i] * v_ph - v_u[i] for i in range(4)]
    xdot += [v_c - road_heave_rate, v_th - road_pitch_rate, v_ph - road_roll_rate]
    xdot += [acc_c, acc_th, acc_ph]
    xdot += [(-F[i] - p["kt"] * d_t[i]) / p["mu"] for i in range(4)]
    xdot += [(-act[i] + f.u(i)) / p["T"] for i in range(4)]
    z = [acc_c, acc_th, acc_ph] + [ALPHA * d for d in d_s] + [BETA * d for d in d_t]
    return plant_from_forms(f, xdot, z)


# --- writing -----------------------------------------------------------------------------------

def num(v):
    v = float(v) + 0.0  # no negative zero
    return repr(v)


def matrix(name, M):
    rows = ["[" + ", ".join(num(v) for v in row) + "]" for row in M]
    pad = " " * (len(name) + 4)
    return name + " = [" + (",\n" + pad).join(rows) + "]\n"


def poles_comment(A, modal, lags):
    """One line per real pole or complex pair, slowest first, with the share of the kinetic
    energy (masses' and inertias' velocity states) that each body, seat or wheel holds in the
    mode. The actuator states `lags` do not feed back from the mechanics, so a mode that moves
    them is an actuator lag (the mechanical modes have no actuator part)."""
    ev, vec = np.linalg.eig(A)
    lines = []
    for k in sorted(range(len(ev)), key=lambda k: (abs(ev[k]), -ev[k].imag)):
        lam = ev[k]
        wn = abs(lam)
        if lam.imag < -1e-9 * max(1.0, wn):
            continue
        energy = [(0.5 * m * abs(vec[i, k]) ** 2, name) for i, (name, m) in modal.items()]
        total = sum(e for e, _ in energy)
        # Largest share first; equal shares (symmetric modes) in the order of the states.
        shares = sorted(((e / total, j, name) for j, (e, name) in enumerate(energy)),
                        key=lambda t: (-round(t[0], 3), t[1])) if total > 0 else []
        if lags and np.linalg.norm(vec[lags, k]) > 1e-9 * np.linalg.norm(vec[:, k]):
            what = "actuator lag"
        else:
            what = ", ".join("%s %.0f %%" % (name, 100 * s) for s, _, name in shares if s >= 0.05)
        if abs(lam.imag) > 1e-9 * max(1.0, wn):
            lines.append("#   %.6g +- %.6gj  (%.4g Hz, damping ratio %.4f): %s" %
                         (lam.real, lam.imag, wn / (2 * math.pi), -lam.real / wn, what))
        else:
            lines.append("#   %.6g: %s" % (lam.real, what))
    return "\n".join(lines) + "\n"


def render(header, plant, modal, lags):
    body = "[plant]\ntype = \"matrices\"\n"
    for key in ("A", "B1", "B2", "C1", "D12"):
        body += matrix(key, plant[key])
    text = header.rstrip("\n") + "\n#\n# Open-loop poles (eigenvalues of A, 1/s; computed when the file was written) and the share\n"
    text += "# of each mode's kinetic energy held by each mass:\n"
    text += poles_comment(plant["A"], modal, lags) + "\n" + body
    return text


def without_poles(text):
    """The text without the pole lines, which follow 'Open-loop poles' up to the blank line."""
    out, in_poles = [], False
    for line in text.splitlines():
        if line.startswith("# Open-loop poles"):
            in_poles = True
        elif in_poles and not line.startswith("#"):
            in_poles = False
        if not in_poles:
            out.append(line)
    return "\n".join(out)


HALF_HEADER = """\
# Half car (pitch plane): 8 states, 2 road inputs, 2 actuators, 6 performance outputs.
# Written by scripts/make_vehicle_plants.py from the equations below; regenerate, do not edit.
# Units SI throughout: kg, kg m^2, N/m, N s/m, m, rad, s, N.
#
# Parameters: body (sprung) mass M = 1200 kg, pitch inertia about the centre of mass (CoM)
# I = 2100 kg m^2, unsprung masses m_f = m_r = 100 kg, per axle: suspension stiffness
# ks = 20000 N/m, damping cs = 1500 N s/m, tyre stiffness kt = 190000 N/m (no tyre damping),
# front axle a = 1.2 m ahead of the CoM, rear axle b = 1.4 m behind it.
#
# Coordinates, measured from the static equilibrium (so gravity drops out), small pitch angles:
#   z_c        heave of the CoM, up positive                                   (m)
#   th         pitch, NOSE UP positive: the body over the front axle is at z_c + a th, over the
#              rear axle at z_c - b th                                        (rad)
#   z_uf, z_ur front and rear wheel (unsprung mass) heights, up positive      (m)
#   r_f, r_r   road heights under the front and rear tyres, up positive       (m)
#   suspension deflections  d_sf = z_c + a th - z_uf,  d_sr = z_c - b th - z_ur  (extension
#   tyre deflections        d_tf = z_uf - r_f,         d_tr = z_ur - r_r         positive)
# the quarter car's conventions (Eq. 2: x1 = z_s - z_u, x2 = z_u - z_r).
#
# Forces: each suspension pushes the body up and its wheel down with
#   F_f = -ks d_sf - cs d_sf' + u_f(t - tau),   F_r = -ks d_sr - cs d_sr' + u_r(t - tau),
# u_f, u_r the actuator forces between body and wheel (positive: body up, wheel down; u of Eq. 1).
# Newton and Euler:
#   M z_c''   = F_f + F_r
#   I th''    = a F_f - b F_r
#   m_f z_uf'' = -F_f - kt d_tf
#   m_r z_ur'' = -F_r - kt d_tr
#
# x = [d_sf, d_sr, d_tf, d_tr, z_c', th', z_uf', z_ur']   (m, m, m, m, m/s, rad/s, m/s, m/s)
# w = [r_f', r_r']    the road VELOCITIES under the front and rear tyres (m/s), as w = z_r' of
#                     Eq. (3); two independent disturbances (no wheelbase preview)
# u = [u_f, u_r]      actuator forces (N), front and rear
# x' = A x + B1 w + B2 u(t - tau):
#   x1' = x5 + a x6 - x7        x2' = x5 - b x6 - x8
#   x3' = x7 - w1               x4' = x8 - w2
#   x5' = (F_f + F_r) / M       x6' = (a F_f - b F_r) / I
#   x7' = (-F_f - kt x3) / m_f  x8' = (-F_r - kt x4) / m_r
#   with F_f = -ks x1 - cs (x5 + a x6 - x7) + u1,  F_r = -ks x2 - cs (x5 - b x6 - x8) + u2.
# z = C1 x + D12 u(t - tau) = [z_c'' (m/s^2), th'' (rad/s^2), 21 d_sf, 21 d_sr, 42 d_tf, 42 d_tr]:
#   rows 1-2 of C1 and D12 are rows 5-6 of A and B2 (the accelerations depend on u: D12 != 0);
#   the weights 21 and 42 are alpha and beta of Eq. (5).
"""

SEAT_HEADER = """\
# Half car with a driver seat and first-order actuator lags: 12 states, 2 road inputs,
# 2 actuator commands, 7 performance outputs.
# Written by scripts/make_vehicle_plants.py from the equations below; regenerate, do not edit.
# Units SI throughout: kg, kg m^2, N/m, N s/m, m, rad, s, N.
#
# The half car of half_car.toml (same parameters, coordinates and sign conventions: M = 1200 kg,
# I = 2100 kg m^2, m_f = m_r = 100 kg, ks = 20000 N/m, cs = 1500 N s/m, kt = 190000 N/m per axle,
# a = 1.2 m, b = 1.4 m; pitch th NOSE UP positive), plus:
#   seat: mass m_p = 80 kg (seat and driver, in addition to M) on a spring k_p = 8000 N/m and a
#     damper c_p = 500 N s/m, mounted on the body x_p = 0.3 m AHEAD of the CoM (the body point
#     under the seat is at z_c + x_p th); z_p = seat height, up positive (m);
#     seat deflection d_p = z_p - z_c - x_p th (extension positive)
#   actuators: each force f obeys T f' = -f + u(t - tau), T = 0.020 s, u the delayed command (N);
#     f acts between body and wheel as u does in half_car.toml (positive: body up, wheel down).
# Forces: F_f = -ks d_sf - cs d_sf' + f_f,  F_r = -ks d_sr - cs d_sr' + f_r (on the body, upward),
#   F_p = k_p d_p + c_p d_p' (the seat suspension on the body, upward; on the seat -F_p).
# Newton and Euler:
#   M z_c''   = F_f + F_r + F_p
#   I th''    = a F_f - b F_r + x_p F_p
#   m_f z_uf'' = -F_f - kt d_tf,   m_r z_ur'' = -F_r - kt d_tr
#   m_p z_p'' = -F_p
#
# x = [d_sf, d_sr, d_tf, d_tr, z_c', th', z_uf', z_ur', d_p, z_p', f_f, f_r]
#     (m, m, m, m, m/s, rad/s, m/s, m/s, m, m/s, N, N): the first 8 are half_car.toml's x
# w = [r_f', r_r']    road velocities under the front and rear tyres (m/s), independent
# u = [u_f, u_r]      actuator commands (N), applied as u(t - tau)
# x' = A x + B1 w + B2 u(t - tau):
#   x1' = x5 + a x6 - x7        x2' = x5 - b x6 - x8
#   x3' = x7 - w1               x4' = x8 - w2
#   x5' = (F_f + F_r + F_p) / M x6' = (a F_f - b F_r + x_p F_p) / I
#   x7' = (-F_f - kt x3) / m_f  x8' = (-F_r - kt x4) / m_r
#   x9' = x10 - x5 - x_p x6     x10' = -F_p / m_p
#   x11' = (-x11 + u1) / T      x12' = (-x12 + u2) / T
#   with F_f = -ks x1 - cs (x5 + a x6 - x7) + x11,  F_r = -ks x2 - cs (x5 - b x6 - x8) + x12,
#        F_p = k_p x9 + c_p (x10 - x5 - x_p x6).
# z = C1 x + D12 u(t - tau) = [z_p'' (m/s^2), z_c'' (m/s^2), th'' (rad/s^2), 21 d_sf, 21 d_sr,
#   42 d_tf, 42 d_tr]: the seat acceleration first, then half_car.toml's z. The accelerations
#   are rows 10, 5, 6 of A; through the lags no output depends on u directly: D12 = 0.
"""

FULL_HEADER = """\
# Full car (body heave, pitch and roll; four wheels) with first-order actuator lags: 18 states,
# 4 road inputs, 4 actuator commands, 11 performance outputs.
# Written by scripts/make_vehicle_plants.py from the equations below; regenerate, do not edit.
# Units SI throughout: kg, kg m^2, N/m, N s/m, m, rad, s, N.
#
# Parameters: body mass M = 1500 kg, pitch inertia I_y = 2500 kg m^2 and roll inertia
# I_x = 500 kg m^2 about the centre of mass (CoM), unsprung mass m_u = 40 kg per wheel, per
# corner ks = 25000 N/m, cs = 1500 N s/m, kt = 200000 N/m (no tyre damping), front axle
# a = 1.2 m ahead of and rear axle b = 1.5 m behind the CoM, track t = 1.5 m (both axles), the
# CoM on the centre line; actuator lag T = 0.020 s.
# Corners i = FL, FR, RL, RR (front left, front right, rear left, rear right) at
#   x_i = a, a, -b, -b (ahead of the CoM) and y_i = t/2, -t/2, t/2, -t/2 (left of the CoM).
#
# Coordinates, from the static equilibrium (gravity drops out), small angles:
#   z_c heave of the CoM, up positive (m); th pitch, NOSE UP positive (rad); ph roll, LEFT SIDE
#   UP positive (rad); the body over corner i is at z_c + x_i th + y_i ph. (This pitch sign is the
#   half car's, opposite to a right-handed rotation about a left-pointing y axis.)
#   z_i wheel heights, r_i road heights under the tyres, up positive (m).
#   suspension deflection d_si = z_c + x_i th + y_i ph - z_i (extension positive).
#
# The road under the car is taken as a PLANE: r_i = r_c + x_i r_th + y_i r_ph. Why: a rigid body
# on four corners is statically indeterminate, so with four independent road velocities the road
# warp W = r_FL - r_FR - r_RL + r_RR (which no rigid motion of the body follows) loads every
# spring, and W = integral of (w_FL - w_FR - w_RL + w_RR) is then an extra state with eigenvalue 0
# that no actuator reaches (warp road velocity -> deflection is an integrator, infinite H-inf
# norm, nothing stabilisable). Taking the road plane drops W: the plant is the standard 7-DOF
# full car, exact for every road that does not twist under the car, and it ignores the warp part
# of w (B1 times (1, -1, -1, 1) is zero).
#   Road plane velocities (exact for a plane, the warp dropping out):
#     r_c' = (b w_front + a w_rear)/(a + b), r_th' = (w_front - w_rear)/(a + b),
#     r_ph' = ((w_FL - w_FR) + (w_RL - w_RR)) / (2 t),
#     with w_front = (w_FL + w_FR)/2, w_rear = (w_RL + w_RR)/2.
#   Body over the road plane: h = z_c - r_c (m), dth = th - r_th (rad), dph = ph - r_ph (rad).
#   Tyre deflection d_ti = z_i - r_i = h + x_i dth + y_i dph - d_si (extension positive).
#
# Forces: corner i's suspension pushes the body up and its wheel down with
#   F_i = -ks d_si - cs d_si' + f_i,   f_i = actuator force (positive: body up, wheel down),
#   T f_i' = -f_i + u_i(t - tau),      u_i = the delayed actuator command (N).
# Newton and Euler:
#   M z_c'' = sum F_i,   I_y th'' = sum x_i F_i,   I_x ph'' = sum y_i F_i,
#   m_u z_i'' = -F_i - kt d_ti.
#
# x = [d_sFL, d_sFR, d_sRL, d_sRR, h, dth, dph, z_c', th', ph', z_FL', z_FR', z_RL', z_RR',
#      f_FL, f_FR, f_RL, f_RR]
#     (m x4, m, rad, rad, m/s, rad/s, rad/s, m/s x4, N x4)
# w = [w_FL, w_FR, w_RL, w_RR] = the road velocities r_i' under the four tyres (m/s)
# u = [u_FL, u_FR, u_RL, u_RR] actuator commands (N), applied as u(t - tau)
# x' = A x + B1 w + B2 u(t - tau):
#   d_si' = z_c' + x_i th' + y_i ph' - z_i'      (rows 1-4)
#   h' = z_c' - r_c',  dth' = th' - r_th',  dph' = ph' - r_ph'    (rows 5-7)
#   z_c'' = sum F_i / M,  th'' = sum x_i F_i / I_y,  ph'' = sum y_i F_i / I_x    (rows 8-10)
#   z_i'' = (-F_i - kt d_ti) / m_u      (rows 11-14)
#   f_i' = (-f_i + u_i) / T             (rows 15-18)
# z = C1 x + D12 u(t - tau) = [z_c'' (m/s^2), th'' (rad/s^2), ph'' (rad/s^2),
#   21 d_sFL, 21 d_sFR, 21 d_sRL, 21 d_sRR, 42 d_tFL, 42 d_tFR, 42 d_tRL, 42 d_tRR]:
#   the accelerations are rows 8-10 of A; through the lags D12 = 0.
"""


def plants():
    """(file name, text) of every plant."""
    h = HALF
    half_modal = {4: ("heave", h["M"]), 5: ("pitch", h["I"]), 6: ("front wheel", h["mf"]), 7: ("rear wheel", h["mr"])}
    seat_modal = dict(half_modal)
    seat_modal[9] = ("seat", SEAT["mp"])
    f = FULL
    full_modal = {7: ("heave", f["M"]), 8: ("pitch", f["Iy"]), 9: ("roll", f["Ix"])}
    for i, corner in enumerate(("FL", "FR", "RL", "RR")):
        full_modal[10 + i] = (corner + " wheel", f["mu"])
    return [
        ("half_car.toml", render(HALF_HEADER, half_car(False), half_modal, [])),
        ("half_car_seat_lags.toml", render(SEAT_HEADER, half_car(True), seat_modal, [10, 11])),
        ("full_car_lags.toml", render(FULL_HEADER, full_car(), full_modal, [14, 15, 16, 17])),
    ]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    examples = os.path.join(here, "..", "data", "examples")
    if sys.argv[1:] == ["--check"]:
        stale = []
        for name, text in plants():
            path = os.path.join(examples, name)
            try:
                with open(path) as f:
                    on_disk = f.read()
            except OSError as e:
                stale.append("%s: %s" % (path, e))
                continue
            if without_poles(on_disk) != without_poles(text):
                stale.append("%s: differs from what scripts/make_vehicle_plants.py writes" % path)
        for line in stale:
            print("make_vehicle_plants: " + line, file=sys.stderr)
        return 1 if stale else 0
    out = sys.argv[1] if len(sys.argv) > 1 else examples
    for name, text in plants():
        with open(os.path.join(out, name), "w") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
