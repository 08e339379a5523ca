"""How long the task-file loader takes on real files, on an alias bomb and on the worst inputs
its limits allow (the median of a few repeats, in milliseconds).

    python bench/bench_source.py --repeats 5
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable
from pathlib import Path

from paperhand.tasks import source
from paperhand.tasks.diagnostics import TaskFileError

LIBRARY = Path(source.__file__).parent / "library"


def billion_laughs() -> str:
    lines = ["a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    for level in "bcdefghi":
        lines.append(f"{level}: &{level} [" + ", ".join([f"*{chr(ord(level) - 1)}"] * 9) + "]")
    return "\n".join(lines) + "\n"


def cases() -> dict[str, str]:
    size = source.MAX_BYTES - 16
    found = {path.name: path.read_text(encoding="utf-8") for path in sorted(LIBRARY.glob("*.yaml"))}
    found["billion laughs"] = billion_laughs()
    found["1 MiB of list items"] = "- a\n" * (size // 4)
    found["1 MiB plain scalar"] = "a: " + "x" * (size - 3)
    found["1 MiB of '['"] = "[" * size
    return found


def median_ms(load: Callable[[], object], repeats: int) -> tuple[float, str]:
    times, outcome = [], ""
    for _ in range(repeats):
        start = time.perf_counter()
        try:
            load()
            outcome = "loaded"
        except TaskFileError as error:
            outcome = error.diagnostics[0].message
        times.append((time.perf_counter() - start) * 1000)
    return statistics.median(times), outcome


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    for name, text in cases().items():
        ms, outcome = median_ms(lambda t=text, n=name: source.load_text(t, n), args.repeats)
        print(f"{name:28s} {len(text):>9d} chars {ms:9.1f} ms  {outcome[:70]}")


if __name__ == "__main__":
    main()
