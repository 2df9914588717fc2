"""``python -m script_addon``: the terminal interpreter (see :mod:`script_addon.cli`)."""

import sys

from .cli import main

sys.exit(main())
