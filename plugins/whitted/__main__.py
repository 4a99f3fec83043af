"""``python -m whitted``: the ``whitted`` command (`whitted.tools.cli`)."""

import sys

from .tools.cli import main

sys.exit(main())
