"""Stand-in for gymnasium.vector: VectorEnv and AutoresetMode only."""

import enum


class AutoresetMode(enum.Enum):
    NEXT_STEP = "NextStep"
    SAME_STEP = "SameStep"
    DISABLED = "Disabled"


class VectorEnv:
    metadata = {"render_modes": []}
