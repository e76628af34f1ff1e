#!/usr/bin/env python3
"""Independent reference values for agon's model zoo (models/*.urdf), from Pinocchio.

agon's dynamics (plant/src/chain) are checked against these values by
tests/tests/model_zoo.rs. Nothing here is a runtime dependency of agon.

Regenerate (from the repository root):

    python3 -m venv /tmp/pinvenv
    /tmp/pinvenv/bin/pip install pin numpy        # PyPI package `pin` = Pinocchio
    /tmp/pinvenv/bin/python tests/reference/zoo_reference.py

which rewrites tests/reference/zoo_reference.json. The JSON records the Pinocchio and
NumPy versions used (the committed file: see its "pinocchio" key).

What is computed, per model and per variant, at 5 states (q, qd) drawn from
numpy.random.default_rng(SEED) uniformly in each joint's limits (or [-pi, pi] for a
continuous joint) and qd uniform in [-2, 2] rad/s (or m/s):

- "M": joint-space inertia matrix, pinocchio.crba (upper triangle mirrored);
- "C": Coriolis matrix, pinocchio.computeCoriolisMatrix (Featherstone's
  Christoffel-consistent factorisation with Mdot - 2 C skew-symmetric);
- "Cqd": C(q, qd) qd = pinocchio.nonLinearEffects(q, qd) - pinocchio.computeGeneralizedGravity(q)
  (an independent path: RNEA), checked here against C @ qd;
- "g": pinocchio.computeGeneralizedGravity;
- "Mdot": C + C^T (the identity Mdot = C + C^T of computeCoriolisMatrix), checked here
  against a central difference of crba along qd (step 1e-6, agreement ~1e-8);
- "tip_p", "tip_R": world position and rotation of the variant's tip frame
  (pinocchio.updateFramePlacements, oMf);
- "tip_in_last_p", "tip_in_last_R" (per variant): the tip frame's constant placement in
  the last moving joint's frame (Pinocchio's Frame.placement);
- "last_p": world position of the origin of the last moving joint's child link (oMi of
  the last joint): the output point of agon's loader before the `--tip` option.

Conventions, to match agon (docs/models.md 1, plant/src/chain/model.rs):
- gravity (0, 0, -9.8) m/s^2 (agon's DEFAULT_GRAVITY), not Pinocchio's default -9.81;
- joint order = the chain's order from the root; the world frame is the root link's
  frame (the URDF's first link), as agon's loader takes it;
- fixed joints are merged into the parent body by Pinocchio's URDF parser, as agon does.

Variants:
- "full": the whole file. Side branches with moving joints (the Panda-like hand's two
  prismatic fingers, finger_joint2 a <mimic> of finger_joint1) are locked at
  FINGER_LOCK = 0.02 m each with pinocchio.buildReducedModel, i.e. folded into the hand
  as rigid bodies. The tip frame is the model's tool frame (TIP below).
- "chain": the file with its side branches removed (SIDE_BRANCHES below: massless
  frames beside the chain, and the fingers with their masses): the unbranched chain
  agon's loader took before kinematic trees. Its tip frame is the chain's leaf link.
"""

import json
import os
import sys
import tempfile
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SEED = 20261220
N_STATES = 5
GRAVITY = np.array([0.0, 0.0, -9.8])
FINGER_LOCK = 0.02

MODELS = {
    "ur5": {
        "file": "models/ur5.urdf",
        "tip": "tool0",
        "chain_tip": "tool0",
        "side_branches": {
            "joints": ["base_link-base_fixed_joint", "wrist_3_link-ft_frame"],
            "links": ["base", "ft_frame"],
        },
        "locked": {},
    },
    "arm7-gripper": {
        "file": "models/arm7-gripper.urdf",
        "tip": "panda_hand_tcp",
        "chain_tip": "panda_hand_tcp",
        "side_branches": {
            "joints": ["panda_finger_joint1", "panda_finger_joint2"],
            "links": ["panda_leftfinger", "panda_rightfinger"],
        },
        "locked": {"panda_finger_joint1": FINGER_LOCK, "panda_finger_joint2": FINGER_LOCK},
    },
    "ta81": {
        "file": "models/ta81.urdf",
        "tip": "tool",
        "chain_tip": "tool",
        "side_branches": {"joints": [], "links": []},
        "locked": {},
    },
}


def strip_side_branches(text, branches):
    """The URDF text without the named joints and links."""
    root = ET.fromstring(text)
    for el in list(root):
        if (el.tag == "joint" and el.get("name") in branches["joints"]) or (
            el.tag == "link" and el.get("name") in branches["links"]
        ):
            root.remove(el)
    return ET.tostring(root, encoding="unicode")


def build(text, locked):
    with tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False) as f:
        f.write(text)
        path = f.name
    try:
        model = pin.buildModelFromUrdf(path)
    finally:
        os.unlink(path)
    if locked:
        q_ref = pin.neutral(model)
        ids = []
        for name, value in locked.items():
            jid = model.getJointId(name)
            q_ref[model.joints[jid].idx_q] = value
            ids.append(jid)
        model = pin.buildReducedModel(model, ids, q_ref)
    model.gravity.linear = GRAVITY
    return model


def bounds(model):
    """Per joint coordinate (size nv) sampling box: the URDF limits, or [-pi, pi] for a
    continuous joint (Pinocchio's JointModelRUBZ, nq = 2, which has no position limit)."""
    lo = np.full(model.nv, -np.pi)
    hi = np.full(model.nv, np.pi)
    for j in model.joints[1:]:
        if j.nq == j.nv:
            lo[j.idx_v] = model.lowerPositionLimit[j.idx_q]
            hi[j.idx_v] = model.upperPositionLimit[j.idx_q]
    return lo, hi


def config(model, angles):
    """Pinocchio's configuration vector for joint coordinates `angles` (agon's q): equal
    for revolute/prismatic joints, (cos, sin) for a continuous joint."""
    return pin.integrate(model, pin.neutral(model), angles)


def terms(model, data, q, qd):
    m = pin.crba(model, data, q)
    m = np.triu(m) + np.triu(m, 1).T
    c = pin.computeCoriolisMatrix(model, data, q, qd).copy()
    g = pin.computeGeneralizedGravity(model, data, q).copy()
    cqd = pin.nonLinearEffects(model, data, q, qd).copy() - g
    mdot = c + c.T
    return m, c, g, cqd, mdot


def evaluate(model, tip, rng):
    data = model.createData()
    tip_id = model.getFrameId(tip)
    assert tip_id < model.nframes, f"no frame {tip}"
    lo, hi = bounds(model)
    states = []
    for _ in range(N_STATES):
        angles = rng.uniform(lo, hi)
        qd = rng.uniform(-2.0, 2.0, model.nv)
        q = config(model, angles)
        m, c, g, cqd, mdot = terms(model, data, q, qd)
        # Independent cross-checks of the identities used above.
        assert np.linalg.norm(c @ qd - cqd) <= 1e-12 * max(1.0, np.linalg.norm(cqd))
        h = 1e-6
        mp = pin.crba(model, data, pin.integrate(model, q, h * qd)).copy()
        mm = pin.crba(model, data, pin.integrate(model, q, -h * qd)).copy()
        fd = (np.triu(mp) + np.triu(mp, 1).T - np.triu(mm) - np.triu(mm, 1).T) / (2 * h)
        assert np.linalg.norm(fd - mdot) <= 1e-7 * max(1.0, np.linalg.norm(mdot))
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        tip_pose = data.oMf[tip_id]
        last = data.oMi[model.njoints - 1]
        states.append(
            {
                "q": angles.tolist(),
                "qd": qd.tolist(),
                "M": m.tolist(),
                "C": c.tolist(),
                "Cqd": cqd.tolist(),
                "g": g.tolist(),
                "Mdot": mdot.tolist(),
                "tip_p": tip_pose.translation.tolist(),
                "tip_R": tip_pose.rotation.tolist(),
                "last_p": last.translation.tolist(),
            }
        )
    return states


def main():
    rng = np.random.default_rng(SEED)
    out = {
        "generator": "tests/reference/zoo_reference.py",
        "pinocchio": pin.__version__,
        "numpy": np.__version__,
        "python": sys.version.split()[0],
        "seed": SEED,
        "gravity": GRAVITY.tolist(),
        "finger_lock": FINGER_LOCK,
        "models": {},
    }
    for key, spec in MODELS.items():
        with open(os.path.join(ROOT, spec["file"]), encoding="utf-8") as f:
            text = f.read()
        variants = {}
        for variant, src, tip, locked in (
            ("full", text, spec["tip"], spec["locked"]),
            ("chain", strip_side_branches(text, spec["side_branches"]), spec["chain_tip"], {}),
        ):
            model = build(src, locked)
            frame = model.frames[model.getFrameId(tip)]
            assert frame.parentJoint == model.njoints - 1, f"{tip} is not on the last joint"
            variants[variant] = {
                "nq": model.nv,
                "joints": [model.names[i] for i in range(1, model.njoints)],
                "tip": tip,
                # The tip frame's placement in the last moving joint's frame (constant).
                "tip_in_last_p": frame.placement.translation.tolist(),
                "tip_in_last_R": frame.placement.rotation.tolist(),
                "states": evaluate(model, tip, rng),
            }
        out["models"][key] = {
            "file": spec["file"],
            "side_branches": spec["side_branches"],
            "locked": spec["locked"],
            "variants": variants,
        }
    path = os.path.join(HERE, "zoo_reference.json")
    with open(path, "w", encoding="utf-8") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print(f"wrote {path} (Pinocchio {pin.__version__})")


if __name__ == "__main__":
    main()
