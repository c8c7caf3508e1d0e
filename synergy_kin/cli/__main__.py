import sys

from synergy_kin.cli import main

sys.exit(main())
