"""The card stack of the shipped separation tasks, and the physics those tasks set, for tests
that build the world directly."""

from paperhand.sheet import SheetSpec

STACK = SheetSpec(size_mm=(91, 55), kind="stack", count=20, thickness_mm=0.2, mass_g=1.5)
TASK_PHYSICS = {
    "timestep_s": 0.0005,
    "card_contact_margin_mm": 0.2,
    "impratio": 1,
    "follower_force_n": 0.2,
}
