#!/usr/bin/env python3
"""Per-state cost of M + C + g for the 7-DOF zoo arm in Pinocchio, from Python.

The counterpart of `cargo bench -p agon-plant --bench zoo` (plant/benches/zoo.rs): the
same file's main chain (fingers removed, as that bench does until agon loads trees), the
same state, gravity (0, 0, -9.8). Each evaluation is pinocchio.crba +
computeCoriolisMatrix + computeGeneralizedGravity called from Python, so the figure
includes three Python-to-C++ calls (and NumPy conversions) per state.

    /tmp/pinvenv/bin/python tests/reference/zoo_pinocchio_timing.py
"""

import os
import timeit

import numpy as np
import pinocchio as pin

import zoo_reference as z

spec = z.MODELS["arm7-gripper"]
with open(os.path.join(z.ROOT, spec["file"]), encoding="utf-8") as f:
    text = z.strip_side_branches(f.read(), spec["side_branches"])
model = z.build(text, {})
data = model.createData()
q = np.array([0.3, -0.5, 0.8, -1.9, 0.4, 1.6, -0.7])
qd = np.array([0.5, -1.2, 0.8, 1.0, -0.6, 0.9, 1.4])


def mcg():
    pin.crba(model, data, q)
    pin.computeCoriolisMatrix(model, data, q, qd)
    pin.computeGeneralizedGravity(model, data, q)


n = 20000
best = min(timeit.repeat(mcg, number=n, repeat=5)) / n
print(f"Pinocchio {pin.__version__} (Python): M + C + g per state {best * 1e6:.3f} us (best of 5 x {n})")
