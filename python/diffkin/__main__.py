"""``python -m diffkin``: the diffkin command (diffkin.cli)."""

import sys

from diffkin._command import main

sys.exit(main())
