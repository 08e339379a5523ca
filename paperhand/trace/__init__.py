"""Tick traces of a run: written as it goes, read back by the views (see docs/trace-format.md)."""
