"""The set of a crease: bending coefficients whose rest angle is the angle a press left.

MuJoCo bends a 2-D flex edge by a quadratic energy ``½ Σ B_ij x_i·x_j`` over the edge's four
vertices (Wardetzky's cotangent operator, built on the flat sheet) plus ``b16 · V``, ``V`` the
triple product of the three edge vectors from the first vertex. Rotating one flap about the
edge by the fold angle φ (0 flat, π folded flat), the flat operator gives ``K0 (1 − cos φ)``.

The same operator built on the folded-flat image of the flap (its far vertex turned through π
about the edge) gives ``K0 (1 + cos φ)``, and ``V`` is ``V1 sin φ``. Mixing the two with weights
``(1 ± cos θ) / 2`` and choosing ``b16`` gives ``K0 (1 − cos(φ − θ))``: the paper's own
stiffness about a rest angle θ, for any θ in [0, π]. MuJoCo's curved-reference term alone (flat
operator plus ``b16``) has its minimum unstable beyond 90°, which is why its own plasticity
saturates there.

The quadratic part is what MuJoCo's discrete integrator treats implicitly; at a flat-folded set
(θ near π), nearly all of the stiffness is in it.
"""

from __future__ import annotations

import numpy as np

COEFFICIENTS = 17
"""Per edge in ``mjModel.flex_bending``: the 4×4 operator, row-major, then ``b16``."""


def fold_angle_deg(x: np.ndarray) -> np.ndarray:
    """Fold angle (degrees, 0 flat, 180 folded flat) of edges given by their four vertices
    ``x`` (…×4×3): the edge's two ends, then the far vertex of each flap."""
    _, u, w = _frame(x)
    cos = np.sum(u * w, axis=-1) / (np.linalg.norm(u, axis=-1) * np.linalg.norm(w, axis=-1))
    return 180.0 - np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def set_coefficients(flat: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The 17 bending coefficients that keep the fold angle of ``x`` (4×3, as
    :func:`fold_angle_deg`), from ``flat``: the edge's coefficients on the flat sheet."""
    b_flat = flat[:16].reshape(4, 4)
    axis, u, w = _frame(x)
    h2, h3 = float(np.linalg.norm(u)), float(np.linalg.norm(w))
    theta = float(np.radians(fold_angle_deg(x)))
    folded = x.copy()
    folded[3] = x[0] + axis * float((x[3] - x[0]) @ axis) + u / h2 * h3
    _, _, vt = np.linalg.svd(np.vstack([np.ones(4), folded.T]))
    alpha = vt[-1] * np.sqrt(b_flat[3, 3]) / abs(vt[-1][3])
    k0 = b_flat[3, 3] * h3**2
    volume = float(np.cross(x[1] - x[0], x[2] - x[0]) @ (x[3] - x[0]))
    v1 = float(np.linalg.norm(x[1] - x[0])) * h2 * h3
    mixed = (1 + np.cos(theta)) / 2 * b_flat + (1 - np.cos(theta)) / 2 * np.outer(alpha, alpha)
    b16 = -k0 * np.sin(theta) * np.sign(volume) / v1
    return np.concatenate([mixed.ravel(), [b16]])


def _frame(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The edge's unit axis and each flap vertex's offset perpendicular to it (…×3 each)."""
    a = x[..., 0, :]
    axis = x[..., 1, :] - a
    axis = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    u = (x[..., 2, :] - a) - np.sum((x[..., 2, :] - a) * axis, axis=-1, keepdims=True) * axis
    w = (x[..., 3, :] - a) - np.sum((x[..., 3, :] - a) * axis, axis=-1, keepdims=True) * axis
    return axis, u, w
