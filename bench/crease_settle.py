"""Does a creased flap left alone come to rest on the layer under it?

An 8 cm sheet of the world's paper (10 mm lattice) is laid folded in half along a row of its
mesh, creased under a bar that presses the fold with its weight, and the bar is taken away.
For each press, the fastest vertical speed of any vertex (mm/s) in each 0.5 s of the 3 s after:

    python bench/crease_settle.py [--self-contact triangles|vertices] [--paper-solref "0.002 1"]

docs/origami.md (The sheet, Contacts) quotes it: on MuJoCo's triangle-against-triangle
self-contact the flap keeps bouncing, on the vertex spheres it lies still.
"""

from __future__ import annotations

import argparse
import json

import paperhand  # noqa: F401  (sets MUJOCO_GL before MuJoCo loads)

# isort: split
import mujoco
import numpy as np

from paperhand.robots.dual_arm import CONTACT_SOLIMP, CONTACT_SOLREF
from paperhand.sheet import SheetSpec
from paperhand.world.crease import CreaseModel, CreaseRule
from paperhand.world.paper_sheet import PaperMaterial, compile_model, sheet_assets, sheet_body
from paperhand.world.sheet_mesh import lattice

SIDE_M = 0.08
MESH = lattice((SIDE_M, SIDE_M), 0.01)
ROWS = np.unique(MESH.points[:, 1])
FOLD_Y = float(ROWS[len(ROWS) // 2])
PRESSES = ((0.3, 0.003), (0.6, 0.003), (0.9, 0.0), (0.6, 0.0), (0.9, 0.003))
"""(bar mass kg, bar's distance from the fold m)."""


def settle(material: PaperMaterial, bar_kg: float, from_fold_m: float) -> dict[str, object]:
    sheet = SheetSpec.square(SIDE_M * 1000)
    stiff = f'solimp="{CONTACT_SOLIMP}" solref="{CONTACT_SOLREF}"'
    model = compile_model(f"""<mujoco><option timestep="0.001" integrator="discrete"
      solver="Newton" cone="elliptic" impratio="10"/>
      <asset>{sheet_assets(sheet)}</asset><worldbody>
      <geom type="plane" size="0.2 0.2 0.01" priority="1" {stiff}/>
      <body name="bar" pos="{SIDE_M / 2} {FOLD_Y - from_fold_m} 0.0066">
        <joint type="slide" axis="0 0 1"/>
        <geom name="bar" type="capsule" size="0.006 {SIDE_M / 2 + 0.005}" euler="0 90 0"
          mass="{bar_kg}" contype="2" conaffinity="2" priority="2" {stiff}/></body>
      {sheet_body(sheet, np.array([0.0, 0.0, 0.0002]), 0.0, MESH, material)}
      </worldbody></mujoco>""", material)
    data = mujoco.MjData(model)
    bar = model.geom("bar").id
    crease = CreaseModel(model, 0, {bar}, CreaseRule(period_steps=1))
    folded = MESH.points.copy()
    far = folded[:, 1] > FOLD_Y + 1e-9
    folded[far, 1] = 2 * FOLD_Y - folded[far, 1]
    folded[far, 2] = 0.001
    data.qpos[1 : 1 + folded.size] = (folded - MESH.points).ravel()  # the set-up: laid folded
    for _ in range(300):
        mujoco.mj_step(model, data)
        crease.after_step(data)
    model.geom_contype[bar] = model.geom_conaffinity[bar] = 0
    rising = model.body_dofadr[model.flex_vertbodyid] + 2
    windows = []
    for _ in range(6):
        fastest = 0.0
        for _ in range(500):
            mujoco.mj_step(model, data)
            fastest = max(fastest, float(np.abs(data.qvel[rising]).max()))
        windows.append(round(fastest * 1000, 1))
    return {"bar_n": round(bar_kg * 9.81, 1), "from_fold_mm": from_fold_m * 1000,
            "creased_edges": len(crease.creased_edges()), "fastest_mm_s_per_half_second": windows}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--self-contact", choices=("triangles", "vertices"), default="triangles")
    parser.add_argument("--paper-solref", default=PaperMaterial().solref)
    args = parser.parse_args()
    material = PaperMaterial(self_contact=args.self_contact, solref=args.paper_solref)
    for bar_kg, from_fold_m in PRESSES:
        row = {"self_contact": args.self_contact, "paper_solref": args.paper_solref}
        print(json.dumps(row | settle(material, bar_kg, from_fold_m)), flush=True)


if __name__ == "__main__":
    main()
