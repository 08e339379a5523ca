"""How far the fold judge reads a hidden target off, against the offset drawn, on the synthetic
frames of the judge's tests (the sheet folded C onto A, C landing off A; A last seen flat).

    python bench/judge_accuracy.py

Prints one Markdown row per direction of the offset: what ``coincide`` (in the plane) reads for
each size, or "cannot tell".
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


def reading(off_mm: np.ndarray) -> str:
    context = RunContext(robot=FrameCamera([flat().frame(0.0), folded(off_mm=tuple(off_mm))
                                            .frame(1.0)]), sheet=SHEET)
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


if __name__ == "__main__":
    main()
