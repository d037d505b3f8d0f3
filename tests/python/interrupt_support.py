"""Child processes that meet Ctrl-C as they would from a terminal: SIGINT at its
default disposition, whatever the test run inherited (a suite started in the
background of a non-interactive shell ignores SIGINT, and so would its children,
and Python then installs no KeyboardInterrupt handler)."""

import signal


def default_sigint() -> None:
    """For ``subprocess.Popen(preexec_fn=...)``: SIGINT back to its default."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
