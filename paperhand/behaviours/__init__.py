"""py_trees behaviours: motion primitives, feedback conditions and sim-clock decorators."""
