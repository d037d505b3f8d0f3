"""Optional dependencies: packages that only one feature needs, installed with
a pip extra rather than with every install (``pip install 'postcapture[campaign]'``
adds what campaigns need).

A feature calls :func:`require` before it imports them, so that a missing
package gives one line saying what to install instead of a traceback from deep
inside the feature (the command line prints it and exits with status 2).
"""

from __future__ import annotations

import importlib


class MissingExtra(ImportError):
    """A feature's optional packages are not installed; the message names the pip
    extra that installs them and the modules that are missing."""


def require(extra: str, feature: str, *modules: str) -> None:
    """Import ``modules``, which ``feature`` (a plural noun such as "campaigns")
    needs and the pip extra ``extra`` installs; raise MissingExtra naming every
    one of them that cannot be imported."""
    missing = []
    for name in modules:
        try:
            importlib.import_module(name)
        except ImportError:
            missing.append(name)
    if missing:
        raise MissingExtra(f"{feature} need the {extra!r} extra: pip install 'postcapture[{extra}]' "
                           f"(missing: {', '.join(missing)})")
