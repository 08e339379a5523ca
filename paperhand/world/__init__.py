"""Simulated worlds behind the MuJoCo HandArm; see :mod:`paperhand.world.base`."""
