"""The one exception type users see: a message that names the problem and the fix."""


class InteractError(Exception):
    """A user-facing error: what is wrong and what to pass, in the library's own terms. `arg`
    names the argument it is about (a parameter such as `candidates` or `overwrite`), so the CLI
    can add the option that sets it. The CLI prints it as one line and exits non-zero."""

    def __init__(self, message: str, arg: str | None = None):
        super().__init__(message)
        self.arg = arg
