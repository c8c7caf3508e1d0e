"""``python -m synergy_kin.cli``: the ``synergy-kin`` command."""

import sys

from synergy_kin.cli import main

if __name__ == "__main__":
    sys.exit(main())
