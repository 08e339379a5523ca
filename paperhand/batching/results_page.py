"""Write the results page from batch folders of one commit: each batch's table, the command
that made it, and the commit. Refuses folders of other or mixed commits, or of a dirty tree.

    python -m paperhand.batching.results_page runs/sep runs/sep-fast -o docs/results.md
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
from pathlib import Path
from typing import Any

from paperhand.batching.folder import SUMMARY_FILE, BatchFolder, latest_rows
from paperhand.batching.table import batch_table, to_markdown


class NotOneVersion(Exception):
    pass


def batch_command(plan: dict[str, Any], directory: Path) -> str:
    """The command that makes the batch again (engine and workers do not change results)."""
    seeds = plan["seeds"]
    words = ["paperhand", "batch", plan["task"], "--trials", str(len(seeds)),
             "--first-seed", str(seeds[0])]
    if plan["trace"]:
        words.append("--trace")
    for key, value in plan["overrides"].items():
        words += ["--set", f"{key}={value}"]
    return shlex.join([*words, "--out", str(directory)])


def results_page(directories: list[Path], output: Path) -> str:
    summaries = [json.loads((d / SUMMARY_FILE).read_text()) for d in directories]
    commits = {s["commit"] for s in summaries}
    for directory, summary in zip(directories, summaries, strict=True):
        if summary["mixed_versions"] or summary["dirty"] or summary["commit"] is None:
            raise NotOneVersion(f"{directory} was not run on one clean commit "
                                f"(mixed: {summary['mixed_versions']}, dirty: {summary['dirty']})")
    if len(commits) != 1:
        raise NotOneVersion(f"the batches come from {len(commits)} commits: {sorted(commits)}")
    (commit,) = commits
    page = ["# Results", "",
            f"Every table below comes from batches run on commit `{commit}`, written by "
            "`python -m paperhand.batching.results_page "
            + " ".join(shlex.quote(str(d)) for d in directories) + f" -o {output}`.", ""]
    for directory, summary in zip(directories, summaries, strict=True):
        plan = BatchFolder(directory).read_plan()
        page += [f"## {summary['task']}", "", "```sh", batch_command(plan, directory), "```",
                 "", to_markdown(batch_table(latest_rows(directory)), title=False), ""]
    return "\n".join(page)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("batches", nargs="+", type=Path)
    parser.add_argument("-o", "--output", type=Path, default=Path("docs/results.md"))
    args = parser.parse_args()
    try:
        text = results_page(args.batches, args.output)
    except (NotOneVersion, OSError, KeyError) as error:
        print(f"results_page: {error}", file=sys.stderr)
        raise SystemExit(2) from None
    args.output.write_text(text)
    print(f"wrote {args.output}", file=sys.stderr)


if __name__ == "__main__":
    main()
