"""Inverse kinematics by the damped Gauss-Newton method (Namiki & Yokosawa 2021, §4.2).

Minimises E(q) = ½ eᵀ W_E e (eq. 1) with the update (eq. 2)

    q_{k+1} = q_k + (J_kᵀ W_E J_k + W_N)⁻¹ J_kᵀ W_E e(q_k),   W_N = E(q_k) I + W̄_N,

where e stacks the position error and the angle-axis orientation error, so that the damping
grows with the error and the small bias W̄_N keeps the step finite near singular postures.
Jacobians come from MuJoCo (``mj_jacSite``) on a scratch ``MjData``; joints are clipped to
their ranges after every step.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np


@dataclass(frozen=True)
class IkWeights:
    position: float = 1.0
    orientation: float = 0.0
    bias: float = 1e-6
    """W̄_N: the small damping that stays when the error vanishes."""


@dataclass(frozen=True)
class IkResult:
    q: np.ndarray
    position_error_m: float
    iterations: int
    jacobian: np.ndarray
    """Position Jacobian (3 × n) at the solution, for small corrections without re-solving."""


def angle_axis(rotation: np.ndarray) -> np.ndarray:
    """The angle-axis vector α(R) of a rotation matrix."""
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, rotation.ravel())
    vel = np.zeros(3)
    mujoco.mju_quat2Vel(vel, quat, 1.0)
    return vel


class DampedGaussNewton:
    """Solves a site position (and optionally orientation) over a chosen set of hinge joints."""

    def __init__(self, model: mujoco.MjModel, site: str, joints: list[str]) -> None:
        self.model = model
        self.data = mujoco.MjData(model)
        self.site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, site)
        ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in joints]
        self.qpos_index = np.array([model.jnt_qposadr[i] for i in ids])
        self.dof_index = np.array([model.jnt_dofadr[i] for i in ids])
        self.low = np.array([model.jnt_range[i][0] for i in ids])
        self.high = np.array([model.jnt_range[i][1] for i in ids])
        self._jacp = np.zeros((3, model.nv))
        self._jacr = np.zeros((3, model.nv))

    def solve(
        self,
        qpos: np.ndarray,
        target: np.ndarray,
        target_rotation: np.ndarray | None = None,
        weights: IkWeights = IkWeights(),
        iterations: int = 30,
        tolerance_m: float = 1e-5,
    ) -> IkResult:
        """Start from the full ``qpos`` (others' joints fixed there); return the chain's q."""
        data = self.data
        data.qpos[:] = qpos
        q = qpos[self.qpos_index].copy()
        use_rotation = target_rotation is not None and weights.orientation > 0
        w = np.r_[np.full(3, weights.position), np.full(3, weights.orientation)]
        if not use_rotation:
            w = w[:3]
        n = len(q)
        error_norm = np.inf
        jp = np.zeros((3, n))
        for k in range(iterations):
            data.qpos[self.qpos_index] = q
            mujoco.mj_kinematics(self.model, data)
            mujoco.mj_comPos(self.model, data)
            position = data.site_xpos[self.site]
            e = target - position
            if use_rotation:
                current = data.site_xmat[self.site].reshape(3, 3)
                e = np.r_[e, angle_axis(target_rotation @ current.T)]
            mujoco.mj_jacSite(self.model, data, self._jacp, self._jacr, self.site)
            jp = self._jacp[:, self.dof_index]
            jac = np.vstack([jp, self._jacr[:, self.dof_index]]) if use_rotation else jp
            error_norm = float(np.linalg.norm(e[:3]))
            if error_norm < tolerance_m:
                return IkResult(q, error_norm, k, jp.copy())
            cost = 0.5 * float(e @ (w * e))
            hessian = jac.T @ (w[:, None] * jac) + (cost + weights.bias) * np.eye(n)
            q = np.clip(q + np.linalg.solve(hessian, jac.T @ (w * e)), self.low, self.high)
        return IkResult(q, error_norm, iterations, jp.copy())
