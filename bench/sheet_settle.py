"""Does a saved sheet come to rest when nothing touches it?

Loads a world saved by ``bench/fold_presses.py --snapshot`` and steps it on, with the robot's
geoms out of the collision (``--robot off``, the default) or left as they were, and reports every
``--every-s``: the sheet's fastest vertex (mm/s), the median height of its vertices (mm), the
number of contacts, and the Newton solver's iterations (the most of the interval) against
``opt.iterations``. ``--set opt.iterations=200`` and the like change the model before the
replay, to find what keeps a sheet restless:

    python bench/sheet_settle.py /tmp/s1_pins --seconds 1 --set opt.tolerance=1e-10

It also reports the sheet's in-plane strain now (edge lengths against the flat sheet's).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import paperhand  # noqa: F401  (sets MUJOCO_GL before MuJoCo loads)

# isort: split
import mujoco
import numpy as np


def _set(model: mujoco.MjModel, assignment: str) -> None:
    """``opt.iterations=200`` or ``flex_damping=1e-4`` (an array is set whole)."""
    path, value = assignment.split("=", 1)
    *parents, name = path.split(".")
    target = model
    for part in parents:
        target = getattr(target, part)
    current = getattr(target, name)
    if isinstance(current, np.ndarray):
        current[...] = float(value)
    else:
        setattr(target, name, type(current)(float(value)))


def _strain(model: mujoco.MjModel, data: mujoco.MjData, rest: np.ndarray) -> list[float]:
    """Percentiles (1, 50, 99) of the sheet's edge strain (length over flat length, minus 1)."""
    edges = model.flex_edge[model.flex_edgeadr[0] : model.flex_edgeadr[0] + model.flex_edgenum[0]]
    start = model.flex_vertadr[0]
    x = data.flexvert_xpos[start : start + model.flex_vertnum[0]]
    now = np.linalg.norm(x[edges[:, 0]] - x[edges[:, 1]], axis=1)
    flat = np.linalg.norm(rest[edges[:, 0]] - rest[edges[:, 1]], axis=1)
    return np.percentile(now / flat - 1, [1, 50, 99]).round(6).tolist()


def run(folder: Path, seconds: float, every_s: float, robot: bool, sets: list[str]) -> dict:
    model = mujoco.MjModel.from_binary_path(str(folder / "model.mjb"))
    for assignment in sets:
        _set(model, assignment)
    data = mujoco.MjData(model)
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    mujoco.mj_setState(model, data, np.load(folder / "state.npy"), spec)
    sheet = np.load(folder / "sheet.npz")
    bodies, rest = sheet["bodies"], sheet["rest"]
    if not robot:
        outside = ~np.isin(model.geom_bodyid, np.append(bodies, 0))
        model.geom_contype[outside] = model.geom_conaffinity[outside] = 0
        data.eq_active[:] = 0
    mujoco.mj_forward(model, data)
    dofs = model.body_dofadr[bodies]
    start = model.flex_vertadr[0]
    count = model.flex_vertnum[0]
    report = {"strain_at_start": _strain(model, data, rest), "iterations_cap": model.opt.iterations,
              "log": []}
    steps = round(every_s / model.opt.timestep)
    for _ in range(round(seconds / every_s)):
        most_iter, speed = 0, 0.0
        for _ in range(steps):
            mujoco.mj_step(model, data)
            most_iter = max(most_iter, int(data.solver_niter[0]))
            v = data.qvel[dofs[:, None] + np.arange(3)]
            speed = max(speed, float(np.linalg.norm(v, axis=1).max()))
        z = data.flexvert_xpos[start : start + count, 2]
        report["log"].append({"t": round(float(data.time), 3), "fastest_mm_s": round(speed * 1000, 1),
                              "median_z_mm": round(float(np.median(z)) * 1000, 2),
                              "ncon": int(data.ncon), "most_iterations": most_iter})
    report["strain_at_end"] = _strain(model, data, rest)
    return report


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", type=Path)
    parser.add_argument("--seconds", type=float, default=1.0)
    parser.add_argument("--every-s", type=float, default=0.05)
    parser.add_argument("--robot", choices=("on", "off"), default="off")
    parser.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE")
    args = parser.parse_args()
    print(json.dumps(run(args.folder, args.seconds, args.every_s, args.robot == "on", args.set)))


if __name__ == "__main__":
    main()
