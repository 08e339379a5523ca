"""A MuJoCo backend for :class:`~paperhand.robots.interface.HandArm`, shared by the worlds.

The world builds the model; :class:`MuJoCoHandArm` drives it like a robot: joint-space PD at
the control rate (1 kHz) inside :meth:`advance`, several physics substeps per control step,
joint groups, fingertip sites whose forces are summed from contacts on named geoms, and
offscreen cameras (shadows off, no multisampling) rendered only when a frame is asked for.
A world may add a ``watchdog`` that names what went wrong (a card ejected, tunnelling); a
NaN in the state is caught here. Wall time spent in physics and rendering is kept in
:attr:`MuJoCoHandArm.wall_s` for benchmarks.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np

from paperhand.robots.interface import (
    CameraIntrinsics,
    Frame,
    HandArm,
    JointReference,
    Pose,
    RobotError,
    RobotFault,
)
from paperhand.robots.pd import PDGains, pd_torque

COARSE_MESHES = (4, 2, 1)
"""(numslices, numstacks, numquads) of a camera with ``coarse_meshes``: the render context
builds its geometry from these when it is made."""


@dataclass(frozen=True)
class CameraSpec:
    width: int
    height: int
    post: Callable[[np.ndarray, float], np.ndarray] | None = None
    """Image effects (noise, exposure) applied to each rendered frame: (rgb, time) -> rgb."""
    coarse_meshes: bool = False
    """Tessellate round geoms coarsely (4 slices, 2 stacks) and draw each box face as one
    quad. For a camera whose view holds flat-shaded boxes only, the image is the same and a
    software-rendered frame costs about a third (docs/sheet-separation.md)."""


@dataclass(frozen=True)
class Fingertip:
    site: str
    geoms: tuple[str, ...]
    """Geoms whose contact forces make up the fingertip's force reading."""


RangeNoise = Callable[[str, float, float], float]
"""(sensor, reading m, time s) -> reading: a range sensor's noise."""


@dataclass(frozen=True)
class HandArmLayout:
    """What the robot is made of, by MJCF names. Each joint has a motor of the same name."""

    name: str
    groups: Mapping[str, Sequence[str]]
    gains: Mapping[str, PDGains]
    fingertips: Mapping[str, Fingertip] = field(default_factory=dict)
    cameras: Mapping[str, CameraSpec] = field(default_factory=dict)
    rangefinders: tuple[str, ...] = ()
    """MJCF ``rangefinder`` sensors readable with ``range_m``."""
    range_noise: RangeNoise | None = None
    decision_period_s: float = 0.005
    control_period_s: float = 0.001


Watchdog = Callable[[mujoco.MjModel, mujoco.MjData], str | None]


class MuJoCoHandArm(HandArm):
    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        layout: HandArmLayout,
        watchdog: Watchdog | None = None,
    ) -> None:
        self.model, self.data, self.layout = model, data, layout
        self._watchdog = watchdog
        self.substeps = max(1, round(layout.control_period_s / model.opt.timestep))
        self.controls_per_decision = max(
            1, round(layout.decision_period_s / layout.control_period_s)
        )
        self._joints = [j for names in layout.groups.values() for j in names]
        self._qpos = {j: model.joint(j).qposadr[0] for j in self._joints}
        self._dof = {j: model.joint(j).dofadr[0] for j in self._joints}
        self._actuator = {j: model.actuator(j).id for j in self._joints}
        self._qadr = np.array([self._qpos[j] for j in self._joints])
        self._dadr = np.array([self._dof[j] for j in self._joints])
        self._aid = np.array([self._actuator[j] for j in self._joints])
        self._kp = np.array([layout.gains[j].kp for j in self._joints])
        self._kd = np.array([layout.gains[j].kd for j in self._joints])
        self._limit = model.actuator_ctrlrange[self._aid].copy()
        self._target = np.empty(len(self._joints))
        self._slices: dict[str, slice] = {}
        start = 0
        for group, names in layout.groups.items():
            self._slices[group] = slice(start, start + len(names))
            start += len(names)
        here = data.qpos[self._qadr].copy()
        self._references: dict[str, JointReference] = {
            g: _constant(here[s]) for g, s in self._slices.items()
        }
        self._torque = np.zeros(len(self._joints))
        self._renderers: dict[str, mujoco.Renderer] = {}
        self._frames: dict[str, Frame] = {}
        self._tip_geoms = {
            name: _geom_mask(model, tip.geoms) for name, tip in layout.fingertips.items()
        }
        self.wall_s = {"physics": 0.0, "rendering": 0.0}
        self.frames_rendered = 0

    # Clock and stepping ------------------------------------------------------------------
    @property
    def name(self) -> str:
        return self.layout.name

    @property
    def time_s(self) -> float:
        return float(self.data.time)

    @property
    def decision_period_s(self) -> float:
        return self.controls_per_decision * self.control_period_s

    @property
    def control_period_s(self) -> float:
        return self.substeps * float(self.model.opt.timestep)

    def advance(self) -> None:
        began = time.perf_counter()
        model, data = self.model, self.data
        for _ in range(self.controls_per_decision):
            self._control()
            for _ in range(self.substeps):
                mujoco.mj_step(model, data)
        self.wall_s["physics"] += time.perf_counter() - began
        self._check()

    def _control(self) -> None:
        t = float(self.data.time)
        target = self._target
        for group, s in self._slices.items():
            target[s] = self._references[group](t)
        q = self.data.qpos[self._qadr]
        qd = self.data.qvel[self._dadr]
        self._torque = pd_torque(target, q, qd, self._kp, self._kd, self._limit)
        self.data.ctrl[self._aid] = self._torque

    def _check(self) -> None:
        data = self.data
        if not (np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all()):
            raise RobotFault("simulation diverged (NaN in the state)", self.time_s)
        if self._watchdog is not None:
            reason = self._watchdog(self.model, data)
            if reason:
                raise RobotFault(reason, self.time_s)

    # Joints ------------------------------------------------------------------------------
    def describe(self) -> Mapping[str, Sequence[str]]:
        return {
            "joints": list(self._joints),
            "groups": list(self.layout.groups),
            "fingertips": list(self.layout.fingertips),
            "cameras": list(self.layout.cameras),
        }

    def _group(self, group: str | None) -> slice:
        if group is None:
            return slice(0, len(self._joints))
        try:
            return self._slices[group]
        except KeyError:
            raise RobotError(f"{self.name} has no joint group {group!r}") from None

    def joint_names(self, group: str | None = None) -> list[str]:
        return self._joints[self._group(group)]

    def joint_positions(self, group: str | None = None) -> np.ndarray:
        return self.data.qpos[self._qadr[self._group(group)]].copy()

    def joint_velocities(self, group: str | None = None) -> np.ndarray:
        return self.data.qvel[self._dadr[self._group(group)]].copy()

    def joint_torques(self, group: str | None = None) -> np.ndarray:
        return self._torque[self._group(group)].copy()

    def set_joint_targets(self, group: str, targets: np.ndarray) -> None:
        s = self._group(group)
        targets = np.asarray(targets, dtype=float)
        if targets.shape != (s.stop - s.start,):
            raise RobotError(f"{group} takes {s.stop - s.start} targets, got {targets.shape}")
        self._references[group] = _constant(targets)

    def set_joint_reference(self, group: str, reference: JointReference) -> None:
        self._group(group)
        self._references[group] = reference

    # Fingertips --------------------------------------------------------------------------
    def _tip(self, fingertip: str) -> Fingertip:
        try:
            return self.layout.fingertips[fingertip]
        except KeyError:
            raise RobotError(f"{self.name} has no fingertip {fingertip!r}") from None

    def fingertip_pose(self, fingertip: str) -> Pose:
        site = self.data.site(self._tip(fingertip).site)
        quaternion = np.empty(4)
        mujoco.mju_mat2Quat(quaternion, site.xmat)
        return Pose(site.xpos.copy(), quaternion)

    def fingertip_force(self, fingertip: str) -> np.ndarray:
        """Sum of contact forces on the fingertip's geoms, acting on the fingertip (N)."""
        self._tip(fingertip)
        data = self.data
        total = np.zeros(3)
        if data.ncon == 0:
            return total
        is_tip = self._tip_geoms[fingertip]
        contacts = data.contact
        first, second = is_tip[contacts.geom1], is_tip[contacts.geom2]
        frames = contacts.frame
        wrench = np.zeros(6)
        for i in np.flatnonzero(first != second):
            mujoco.mj_contactForce(self.model, data, int(i), wrench)
            force = frames[i].reshape(3, 3).T @ wrench[:3]
            total += -force if first[i] else force
        return total

    # Range sensors -----------------------------------------------------------------------
    def range_m(self, sensor: str) -> float:
        """A rangefinder's reading (m) at the last physics step; −1 when its ray hits nothing."""
        if sensor not in self.layout.rangefinders:
            raise RobotError(f"{self.name} has no range sensor {sensor!r}")
        reading = float(self.data.sensor(sensor).data[0])
        noise = self.layout.range_noise
        return reading if noise is None else noise(sensor, reading, self.time_s)

    # Cameras -----------------------------------------------------------------------------
    def camera_frame(self, camera: str) -> Frame:
        cached = self._frames.get(camera)
        if cached is not None and cached.time_s == self.time_s:
            return cached
        spec = self._camera(camera)
        began = time.perf_counter()
        renderer = self._renderer(camera, spec)
        renderer.update_scene(self.data, camera=camera)
        renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        rgb = renderer.render()
        if spec.post is not None:
            rgb = spec.post(rgb, self.time_s)
        self.wall_s["rendering"] += time.perf_counter() - began
        self.frames_rendered += 1
        frame = Frame(camera, self.time_s, rgb, self.camera_intrinsics(camera))
        self._frames[camera] = frame
        return frame

    def camera_intrinsics(self, camera: str) -> CameraIntrinsics:
        spec = self._camera(camera)
        cam = self.data.camera(camera)
        fovy = np.radians(self.model.camera(camera).fovy[0])
        f = 0.5 * spec.height / np.tan(0.5 * fovy)
        quaternion = np.empty(4)
        mujoco.mju_mat2Quat(quaternion, cam.xmat)
        pose = Pose(cam.xpos.copy(), quaternion)
        w, h = spec.width, spec.height
        return CameraIntrinsics(w, h, f, f, w / 2, h / 2, pose)

    def _camera(self, camera: str) -> CameraSpec:
        try:
            return self.layout.cameras[camera]
        except KeyError:
            raise RobotError(f"{self.name} has no camera {camera!r}") from None

    def _renderer(self, camera: str, spec: CameraSpec) -> mujoco.Renderer:
        renderer = self._renderers.get(camera)
        if renderer is None:
            quality = self.model.vis.quality
            quality.offsamples = 0
            kept = (quality.numslices, quality.numstacks, quality.numquads)
            if spec.coarse_meshes:
                quality.numslices, quality.numstacks, quality.numquads = COARSE_MESHES
            try:
                renderer = mujoco.Renderer(self.model, spec.height, spec.width)
            finally:
                quality.numslices, quality.numstacks, quality.numquads = kept
            self._renderers[camera] = renderer
        return renderer

    def close(self) -> None:
        for renderer in self._renderers.values():
            renderer.close()
        self._renderers.clear()


def _geom_mask(model: mujoco.MjModel, names: Sequence[str]) -> np.ndarray:
    mask = np.zeros(model.ngeom, dtype=bool)
    mask[[model.geom(g).id for g in names]] = True
    return mask


def _constant(values: np.ndarray) -> JointReference:
    held = np.array(values, dtype=float)
    return lambda t: held
