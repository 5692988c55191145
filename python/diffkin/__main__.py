"""``python -m diffkin``: the diffkin command (diffkin.cli)."""

import sys

from diffkin.cli import main

sys.exit(main())
