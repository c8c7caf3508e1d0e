"""What a hand is: its description, Pinocchio model, joint order, reference points and config."""

from synergy_kin.hands.builtin import *  # noqa: F401,F403
from synergy_kin.hands.config import *  # noqa: F401,F403
from synergy_kin.hands.hand import *  # noqa: F401,F403
