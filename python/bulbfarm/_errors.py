"""bulbfarm's exceptions: each carries the CLI's message as its text and the CLI's exit code as `code`."""


class Error(Exception):
    """A bulbfarm error. `hint` says what to do; `file`, `line`, `column` and `pointer` (an RFC 6901 JSON
    pointer) say where in a timeline the error is, when it is in one (None otherwise)."""

    def __init__(self, message, code=1, hint="", file="", line=0, column=0, pointer=""):
        super().__init__(message)
        self.code = code
        self.hint = hint or None
        self.file = file or None
        self.line = line or None
        self.column = column or None
        self.pointer = pointer or None


class TimelineError(Error, ValueError):
    """Bad input (the CLI's exit 2): a timeline or scene, an argument, a refused job directory."""


class Failure(Error, RuntimeError):
    """Not the input's fault (the CLI's exit 1): I/O, a missing tool, a worker that cannot start."""


class FramesFailed(Error):
    """Frames failed or do not verify (the CLI's exit 3); the rest of the job is done."""
