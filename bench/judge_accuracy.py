"""How far the fold judge reads a hidden target off, against the offset drawn, on the synthetic
frames of the judge's tests (the sheet folded C onto A, C landing off A; A last seen flat).

    python bench/judge_accuracy.py

Prints one Markdown row per direction of the offset: what ``coincide`` (in the plane) reads for
each size, or "cannot tell"; then the same for folds not pressed yet, whose paper curls over in
a loop of a given radius at the crease.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from folded_frames import SHEET, FrameCamera, flat, folded

from paperhand.behaviours.conditions.coincide import Coincide, CoincideParams
from paperhand.behaviours.context import RunContext
from paperhand.behaviours.origami_vision import look

SIZES_MM = (0.0, 3.0, 5.0, 10.0, 15.0)
DIRECTIONS = {
    "past A (diagonal, under the flap)": (-1.0, -1.0),
    "short of A (diagonal)": (1.0, 1.0),
    "along the crease": (1.0, -1.0),
    "toward B (+x)": (1.0, 0.0),
    "away from B (-x)": (-1.0, 0.0),
    "toward D (+y)": (0.0, 1.0),
    "away from D (-y)": (0.0, -1.0),
}


LOOPS_MM = (1.0, 2.0, 3.0, 5.0)
LOOP_OFFSETS = {"on A": (0.0, 0.0), "3 mm toward B": (3.0, 0.0),
                "15 mm past A": (-15 / np.sqrt(2), -15 / np.sqrt(2))}


def reading(off_mm: np.ndarray, loop_mm: float = 0.0) -> str:
    now = folded(off_mm=tuple(off_mm), loop_mm=loop_mm).frame(1.0)
    context = RunContext(robot=FrameCamera([flat().frame(0.0), now]), sheet=SHEET)
    node = Coincide("coincide", CoincideParams(points=("C", "A"), within_mm=100.0))
    node.setup(context=context)
    look(context)
    _, message = node.evaluate()
    return "cannot tell" if message.startswith("cannot tell") else message.split(" mm")[0][4:]


def main() -> None:
    print("| C lands off A | " + " | ".join(f"{s:g} mm" for s in SIZES_MM) + " |")
    print("|---|" + "---|" * len(SIZES_MM))
    for name, direction in DIRECTIONS.items():
        unit = np.array(direction) / np.linalg.norm(direction)
        print(f"| {name} | " + " | ".join(reading(unit * s) for s in SIZES_MM) + " |", flush=True)
    print()
    print("| C lands | " + " | ".join(f"loop {r:g} mm" for r in LOOPS_MM) + " |")
    print("|---|" + "---|" * len(LOOPS_MM))
    for name, off in LOOP_OFFSETS.items():
        cells = [reading(np.array(off), r) for r in LOOPS_MM]
        print(f"| {name} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
