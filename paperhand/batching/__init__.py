"""``paperhand batch``: many seeds of one task on local processes or a Ray cluster, each trial
in its own folder, resumable, with the provenance every table needs."""
