"""The peer baseline of the Y1 closed-loop benchmark (docs/experiments.md Y1): SciPy's
RK45 (rtol 1e-8) on the stiff thesis rig (docs/models.md 2.1), computed torque with
wn = 125.6 rad/s, zeta = 0.707 [Y97 (3.3)], the pseudo-inverse allocation with the
bias N = 0.055 N m [Y97 (3.6)], the 4 cm circle at 5 rad/s from rest at (0.04, 0),
3 s with output every 1 ms -- the run `cargo bench -p agon-tests --bench closed_loop`
times for agon (there with a 1e-4 s digital controller and agon's allocations).

    pip install numpy scipy && python3 tests/benches/peers/y1_scipy.py

Prints the median of 5 runs and the final radial error (a check that it tracks).
Never a runtime dependency of agon: only for the ratio in a note.
"""
import time

import numpy as np
from scipy.integrate import solve_ivp

a, m, r, J = 0.08, 0.01, 0.01, 1e-6
P = np.array([[-a, 0.0], [0.0, -a], [a, 0.0], [0.0, a]])
wn, zeta = 125.6, 0.707
kp, kv = wn * wn, 2.0 * zeta * wn
N = 0.055
R0, om = 0.04, 5.0


def geometry(q, qd):
    d = P - q
    l = np.linalg.norm(d, axis=1)
    b = d / l[:, None]
    W = b.T  # 2 x 4
    Wd = np.stack([-(qd - bi * (bi @ qd)) / li for bi, li in zip(b, l)], axis=1)
    return W, Wd


def rhs(t, x):
    q, qd = x[:2], x[2:]
    W, Wd = geometry(q, qd)
    M = m * r * r * np.eye(2) + J * W @ W.T
    C = J * W @ Wd.T
    qd_d = R0 * np.array([np.cos(om * t), np.sin(om * t)])
    vd = R0 * om * np.array([-np.sin(om * t), np.cos(om * t)])
    ad = -R0 * om * om * np.array([np.cos(om * t), np.sin(om * t)])
    w = M @ (ad - kp * (q - qd_d) - kv * (qd - vd)) + C @ qd
    B = r * W
    Bp = np.linalg.pinv(B)
    T = Bp @ w + (np.eye(4) - Bp @ B) @ (N * np.ones(4))
    qdd = np.linalg.solve(M, r * W @ T - C @ qd)
    return np.concatenate([qd, qdd])


def run():
    t_eval = np.linspace(0.0, 3.0, 3001)
    return solve_ivp(rhs, (0.0, 3.0), [R0, 0.0, 0.0, 0.0], method="RK45", rtol=1e-8, atol=1e-12, t_eval=t_eval)


times = []
for _ in range(5):
    t0 = time.perf_counter()
    sol = run()
    times.append(time.perf_counter() - t0)
q = sol.y[:2, -1]
print(f"scipy RK45 rtol 1e-8, Y1 3 s: median {np.median(times) * 1e3:.1f} ms over 5 runs "
      f"(min {min(times) * 1e3:.1f} ms); {sol.nfev} rhs evaluations; "
      f"final radial error {abs(np.hypot(*q) - R0):.2e} m")
