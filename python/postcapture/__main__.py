"""``python -m postcapture``: the command line (see ``postcapture.cli``)."""

import sys

from .cli import main

sys.exit(main())
