"""A corpus of wrong task and library files, one mistake each (``tests/corpus/``).

Each file's first line says the one error ``paperhand validate`` must report for it, as
``# expect: LINE:COL MESSAGE``; the second whether the editor schema ``rejects`` it or
``accepts`` it (mistakes that need the whole task, such as points of the sheet or macros of an
included file, are for ``validate`` alone) or whether it is ``not YAML`` at all.
"""

from __future__ import annotations

import re
from pathlib import Path

import jsonschema
import pytest
from typer.testing import CliRunner

from paperhand.catalog import default_catalog
from paperhand.cli import app
from paperhand.tasks.json_schema import task_json_schema
from paperhand.tasks.load import LIBRARY_DIR
from paperhand.tasks.source import load_file

CORPUS = sorted((Path(__file__).parent / "corpus").glob("*.yaml"))
EXPECT = re.compile(r"# expect: (\d+):(\d+) (.+)\n# schema: (rejects|accepts|not YAML)\n")


def expectation(path: Path) -> tuple[int, int, str, str]:
    found = EXPECT.match(path.read_text(encoding="utf-8"))
    assert found, f"{path.name} does not start with its expectation"
    return int(found[1]), int(found[2]), found[3], found[4]


@pytest.fixture(scope="module")
def schema_validator() -> jsonschema.protocols.Validator:
    schema = task_json_schema(default_catalog())
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def test_the_corpus_covers_at_least_sixty_mistakes():
    assert len(CORPUS) >= 60


@pytest.mark.parametrize("path", CORPUS, ids=lambda p: p.stem)
def test_each_wrong_file_gives_exactly_its_error(path):
    line, col, message, _ = expectation(path)
    result = CliRunner().invoke(app, ["validate", str(path)])
    assert result.exit_code == 2, result.output
    assert isinstance(result.exception, SystemExit), result.exception
    assert "Traceback" not in result.output
    errors = [text for text in result.output.splitlines() if ": error: " in text]
    assert errors == [f"{path}:{line}:{col}: error: {message}"], result.output


@pytest.mark.parametrize("path", CORPUS, ids=lambda p: p.stem)
def test_the_schema_rejects_the_files_wrong_by_schema(path, schema_validator):
    *_, verdict = expectation(path)
    if verdict == "not YAML":
        return
    document, _ = load_file(path)
    errors = list(schema_validator.iter_errors(document))
    assert (verdict == "rejects") == bool(errors), [e.message for e in errors]


@pytest.mark.parametrize("path", sorted(LIBRARY_DIR.glob("*.yaml")), ids=lambda p: p.stem)
def test_the_schema_accepts_every_shipped_task_and_library(path, schema_validator):
    document, _ = load_file(path)
    errors = [f"{'/'.join(map(str, e.absolute_path))}: {e.message}"
              for e in schema_validator.iter_errors(document)]
    assert errors == []
