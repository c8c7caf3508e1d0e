"""``python -m synergy_kin.cli``: the ``synergy-kin`` command."""

import sys

from synergy_kin.cli import entry

if __name__ == "__main__":
    sys.exit(entry())
