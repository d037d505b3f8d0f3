"""Child processes that meet Ctrl-C as they would from a terminal. A suite started
in the background of a non-interactive shell ignores SIGINT, its children inherit
that, and Python then installs no KeyboardInterrupt handler in them. A handled
signal, unlike an ignored one, is reset to its default at exec: so while a child
is started, this process handles SIGINT (without forking Python code into the
child, which is unsafe beside threads)."""

import contextlib
import signal


@contextlib.contextmanager
def children_get_default_sigint():
    """Children started in this block begin with SIGINT at its default."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
