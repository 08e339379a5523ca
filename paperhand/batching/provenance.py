"""Which version of the code and of the task a batch ran: the commit, whether the tree had
uncommitted changes, and a hash of the task file and of the files it includes."""

from __future__ import annotations

import hashlib
import subprocess
from pathlib import Path
from typing import Any

SOURCE_DIR = Path(__file__).resolve().parents[2]


def _git(*args: str) -> str | None:
    try:
        done = subprocess.run(["git", "-C", str(SOURCE_DIR), *args], capture_output=True,
                              text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return done.stdout.strip() if done.returncode == 0 else None


def source_version() -> dict[str, Any]:
    """``{"commit": sha or None, "dirty": bool or None}`` of the installed paperhand sources.

    ``dirty`` counts changes to tracked files only: outputs such as ``runs/`` do not make a
    tree dirty.
    """
    commit = _git("rev-parse", "HEAD")
    if commit is None:
        return {"commit": None, "dirty": None}
    status = _git("status", "--porcelain", "--untracked-files=no")
    return {"commit": commit, "dirty": bool(status) if status is not None else None}


def task_hash(task_file: Path) -> str:
    """SHA-256 of the task file's bytes, and of the local files it includes, in order."""
    digest = hashlib.sha256(task_file.read_bytes())
    for included in _included_files(task_file):
        digest.update(included.read_bytes())
    return digest.hexdigest()


def _included_files(task_file: Path) -> list[Path]:
    from paperhand.tasks.source import load_file

    doc, _ = load_file(task_file)
    names = doc.get("include", []) if isinstance(doc, dict) else []
    paths = []
    for name in names if isinstance(names, list) else []:
        if isinstance(name, str) and not name.startswith("paperhand:"):
            path = (task_file.parent / name).resolve()
            if path.is_file():
                paths.append(path)
    return paths
