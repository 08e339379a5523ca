"""Names and version of the trace format; docs/trace-format.md describes the records."""

FORMAT = "paperhand/trace"
VERSION = 1
TRACE_FILE = "trace.jsonl"
FRAMES_DIR = "frames"
STATUSES = ("INVALID", "RUNNING", "SUCCESS", "FAILURE")
