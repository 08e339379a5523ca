"""The MuJoCo backend of the dual-arm robot: PD and impedance at 1 kHz, IK, cameras.

Fingertip forces are what each fingertip's force sensor (``dual_arm.ft_sensor``) reads at
every control step: the MJCF sensor in the sensor's frame, tared once at start, with Gaussian
noise of ``force_noise_n`` from the robot's seeded generator, rotated to the base frame and
negated, since MuJoCo reports the force the tip exerts on its parent and the interface wants the
force on the fingertip from the world. MuJoCo's sensor leaves out contacts with a flex (the
sheet), so those are added to the reading. Like a real sensor it also feels the tip body's own
weight and inertia: after the tare, the weight reappears as the fingertip turns (at most twice
5 g × g, about 0.1 N; docs/origami.md). The exact contact sum stays available as
:meth:`DualArmRobot.contact_force` for evaluation and tests.

Cartesian fingertip targets become joint targets through damped Gauss-Newton IK of the
finger's own joints; the arm's XYZ sliders follow the hand's active fingertips so that the
fingers work near their rest posture, unless the arm is held (``hold_wrist``): then moving one
finger cannot drag a finger of the same hand that pins something. Impedance (eq. 3) shifts a
fingertip along its axis at every control step, through the finger's Jacobian at its IK
solution.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from paperhand.robots import dual_arm
from paperhand.robots.ik import DampedGaussNewton, IkWeights
from paperhand.robots.impedance import PositionImpedance
from paperhand.robots.interface import (
    CameraIntrinsics,
    Frame,
    HandArm,
    ImpedanceSetpoint,
    JointReference,
    Pose,
    RobotError,
    RobotFault,
)

StepHook = Callable[[mujoco.MjData], None]
WRIST_SPEED_M_S = 0.12
"""The arm carries the hand at most this fast, so that the fingers' IK stays trackable."""
GripHook = Callable[[str, bool], None]


@dataclass(frozen=True)
class CameraSpec:
    name: str
    width: int
    height: int
    depth_noise_m: float = 0.0
    rgb_noise: float = 0.0


class DualArmRobot(HandArm):
    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        cameras: Sequence[CameraSpec],
        rng: np.random.Generator,
        after_step: StepHook,
        grip: GripHook,
        decision_period_s: float = 0.01,
        force_noise_n: float = 0.0,
    ) -> None:
        self.model, self.data = model, data
        self._after_step, self._grip = after_step, grip
        self._camera_seed = int(rng.integers(2**63))
        self._decision = decision_period_s
        self._cameras = {c.name: c for c in cameras}
        self._renderers: dict[tuple[int, int], mujoco.Renderer] = {}
        self._groups = self._make_groups()
        self._joint_ids = {
            j: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in self.joint_names()
        }
        self._qpos = {j: model.jnt_qposadr[i] for j, i in self._joint_ids.items()}
        self._dof = {j: model.jnt_dofadr[i] for j, i in self._joint_ids.items()}
        self._actuator = {
            j: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, f"{j}_pd")
            for j in self.joint_names()
        }
        self._references: dict[str, JointReference] = {}
        self._home = dual_arm.home_positions()
        for joint, value in self._home.items():
            data.qpos[self._qpos[joint]] = value
            data.ctrl[self._actuator[joint]] = value
        mujoco.mj_forward(model, data)
        self._tip_geom = {
            f: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, dual_arm.tip_geom(f))
            for f in dual_arm.FINGERTIPS
        }
        self._tip_ids = np.array(list(self._tip_geom.values()))
        self._tip_index = {g: k for k, g in enumerate(self._tip_ids.tolist())}
        self._tip_site = {
            f: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, dual_arm.tip_site(f))
            for f in dual_arm.FINGERTIPS
        }
        self._ik = self._make_ik(model)
        self._rest_offset = self._rest_offsets()
        self._targets: dict[str, np.ndarray] = {}
        self._finger_q: dict[str, np.ndarray] = {}
        self._finger_jz: dict[str, np.ndarray] = {}
        self._impedance: dict[str, tuple[ImpedanceSetpoint, PositionImpedance]] = {}
        self._force_buffer = np.zeros(6)
        self._force_noise_n = force_noise_n
        self._force_rng = rng.spawn(1)[0]
        self._ft_adr = np.array([
            model.sensor_adr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR,
                                               dual_arm.ft_sensor(f))]
            for f in dual_arm.FINGERTIPS
        ])[:, None] + np.arange(3)
        self._ft_site = np.array(
            [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{f}_ft_site")
             for f in dual_arm.FINGERTIPS]
        )
        self._ft_tare = data.sensordata[self._ft_adr].copy()
        self._forces: dict[str, np.ndarray] = {f: np.zeros(3) for f in dual_arm.FINGERTIPS}
        self.ik_solves = 0
        self._wrist_pending: dict[str, bool] = {}
        self._held_arms: set[str] = set()

    # Names ----------------------------------------------------------------------------
    @property
    def name(self) -> str:
        return "dual-arm"

    @property
    def time_s(self) -> float:
        return float(self.data.time)

    @property
    def decision_period_s(self) -> float:
        return self._decision

    @property
    def control_period_s(self) -> float:
        return float(self.model.opt.timestep)

    def _make_groups(self) -> dict[str, list[str]]:
        groups: dict[str, list[str]] = {}
        for arm in dual_arm.ARMS:
            groups[f"{arm.name}_arm"] = dual_arm.slider_names(arm)
            groups[f"{arm.name}_wrist"] = dual_arm.wrist_names(arm)
            for finger in arm.fingers:
                groups[finger.name] = dual_arm.finger_joint_names(finger)
        return groups

    def describe(self) -> Mapping[str, Sequence[str]]:
        return {
            "joints": self.joint_names(),
            "groups": sorted(self._groups),
            "fingertips": list(dual_arm.FINGERTIPS),
            "cameras": sorted(self._cameras),
        }

    def joint_names(self, group: str | None = None) -> list[str]:
        if group is None:
            return [j for g in self._groups.values() for j in g]
        if group not in self._groups:
            raise RobotError(f"unknown joint group {group!r}; groups: {sorted(self._groups)}")
        return list(self._groups[group])

    # Joints ---------------------------------------------------------------------------
    def joint_positions(self, group: str | None = None) -> np.ndarray:
        return np.array([self.data.qpos[self._qpos[j]] for j in self.joint_names(group)])

    def joint_velocities(self, group: str | None = None) -> np.ndarray:
        return np.array([self.data.qvel[self._dof[j]] for j in self.joint_names(group)])

    def joint_torques(self, group: str | None = None) -> np.ndarray:
        return np.array(
            [self.data.actuator_force[self._actuator[j]] for j in self.joint_names(group)]
        )

    def set_joint_targets(self, group: str, targets: np.ndarray) -> None:
        names = self.joint_names(group)
        if len(targets) != len(names):
            raise RobotError(f"{group} has {len(names)} joints, got {len(targets)} targets")
        for finger in [f for f in self._targets if f == group]:
            del self._targets[finger]
        self._references.pop(group, None)
        for joint, value in zip(names, targets, strict=True):
            self.data.ctrl[self._actuator[joint]] = value
        for arm in dual_arm.ARMS:
            if group in (f"{arm.name}_wrist", f"{arm.name}_arm"):
                self._solve_hand(arm)

    def set_joint_reference(self, group: str, reference: JointReference) -> None:
        self.joint_names(group)
        self._references[group] = reference

    # Fingertips -----------------------------------------------------------------------
    def fingertip_pose(self, fingertip: str) -> Pose:
        site = self._site(fingertip)
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, self.data.site_xmat[site])
        return Pose(self.data.site_xpos[site].copy(), quat)

    def fingertip_force(self, fingertip: str) -> np.ndarray:
        """The fingertip's force sensor at the last control step (N, base frame, on the tip)."""
        self._site(fingertip)
        return self._forces[fingertip].copy()

    def contact_force(self, fingertip: str) -> np.ndarray:
        """Ground truth, for evaluation and tests: the exact contact force sum on the tip (N)."""
        self._site(fingertip)
        total, geom = np.zeros(3), self._tip_geom[fingertip]
        for i in range(self.data.ncon):
            contact = self.data.contact[i]
            for side in (0, 1):
                if int(contact.geom[side]) != geom:
                    continue
                mujoco.mj_contactForce(self.model, self.data, i, self._force_buffer)
                world = contact.frame.reshape(3, 3).T @ self._force_buffer[:3]
                total += -world if side == 0 else world
        return total

    def set_fingertip_target(self, fingertip: str, position: np.ndarray) -> None:
        self._site(fingertip)
        self._targets[fingertip] = np.asarray(position, dtype=float).copy()
        self._solve_hand(self._arm_of(fingertip))

    def release_fingertip(self, fingertip: str) -> None:
        """Stop Cartesian control of a fingertip: it returns to its rest posture."""
        self._targets.pop(fingertip, None)
        self._impedance.pop(fingertip, None)
        finger = self._finger(fingertip)
        self._finger_q.pop(fingertip, None)
        self._finger_jz.pop(fingertip, None)
        park = np.radians(finger.park_deg)
        for joint, value in zip(dual_arm.finger_joint_names(finger), park, strict=True):
            self.data.ctrl[self._actuator[joint]] = value
        self._solve_hand(self._arm_of(fingertip))

    def hold_wrist(self, fingertip: str, held: bool) -> None:
        arm = self._arm_of(fingertip)
        if held:
            self._held_arms.add(arm.name)
        else:
            self._held_arms.discard(arm.name)
            self._solve_hand(arm)

    def set_impedance(self, fingertip: str, setpoint: ImpedanceSetpoint | None) -> None:
        self._site(fingertip)
        if setpoint is None:
            self._impedance.pop(fingertip, None)
            return
        if fingertip not in self._targets:
            raise RobotError(f"impedance on {fingertip} needs a fingertip target first")
        law = PositionImpedance(
            setpoint.target_force_n, setpoint.mass, setpoint.damping, setpoint.stiffness,
            self.control_period_s,
        )
        self._impedance[fingertip] = (setpoint, law)

    def impedance_offset_m(self, fingertip: str) -> float:
        entry = self._impedance.get(fingertip)
        return entry[1].offset_m if entry else 0.0

    def set_grip(self, fingertip: str, closed: bool) -> None:
        """Close or open the pinch of a fingertip (nail against pad) on whatever it presses."""
        self._site(fingertip)
        self._grip(fingertip, closed)

    # Cameras --------------------------------------------------------------------------
    def camera_intrinsics(self, camera: str) -> CameraIntrinsics:
        spec = self._camera(camera)
        cam = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        fy = 0.5 * spec.height / np.tan(np.radians(self.model.cam_fovy[cam]) / 2)
        rotation = self.data.cam_xmat[cam].reshape(3, 3) @ np.diag([1.0, -1.0, -1.0])
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, rotation.ravel())
        pose = Pose(self.data.cam_xpos[cam].copy(), quat)
        return CameraIntrinsics(spec.width, spec.height, fy, fy, spec.width / 2, spec.height / 2,
                                pose)

    def camera_frame(self, camera: str) -> Frame:
        spec = self._camera(camera)
        renderer = self._renderer(spec)
        renderer.update_scene(self.data, camera)
        renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        rgb = renderer.render().copy()
        renderer.enable_depth_rendering()
        renderer.update_scene(self.data, camera)
        depth = renderer.render().astype(np.float32)
        renderer.disable_depth_rendering()
        noise = self._frame_noise(camera)
        if spec.rgb_noise > 0:
            rgb = np.clip(rgb + noise.normal(0.0, spec.rgb_noise, rgb.shape), 0, 255).astype(
                np.uint8
            )
        if spec.depth_noise_m > 0:
            depth = depth + noise.normal(0.0, spec.depth_noise_m, depth.shape).astype(np.float32)
        return Frame(camera, self.time_s, rgb, self.camera_intrinsics(camera), depth)

    def _frame_noise(self, camera: str) -> np.random.Generator:
        """The noise of a frame depends on (seed, camera, physics step) alone, so a frame that
        a video or a trace renders leaves every frame the behaviours see as it was."""
        step = round(self.data.time / self.model.opt.timestep)
        index = list(self._cameras).index(camera)
        return np.random.default_rng((self._camera_seed, index, step))

    # Time -----------------------------------------------------------------------------
    def advance(self) -> None:
        for arm in dual_arm.ARMS:
            if self._wrist_pending.get(arm.name):
                self._solve_hand(arm)
        steps = max(1, round(self._decision / self.control_period_s))
        for _ in range(steps):
            self._control_step()
            mujoco.mj_step(self.model, self.data)
            self._read_force_sensors()
            self._after_step(self.data)
            if not np.isfinite(self.data.qpos).all() or self.data.warning[
                mujoco.mjtWarning.mjWARN_BADQACC
            ].number:
                raise RobotFault("simulation diverged", self.time_s)

    def rebind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Carry on in a new model of the same robot (the world refined its sheet): joint,
        actuator, sensor, site and geom addresses must be the same; the IK and the cameras'
        renderers are rebuilt on it, and every command, reference and impedance carries on."""
        for joint, adr in self._qpos.items():
            if model.jnt_qposadr[model.joint(joint).id] != adr:
                raise RobotError(f"joint {joint} moved in the new model")
        same = (
            all(model.site(i).name == self.model.site(i).name for i in self._tip_site.values())
            and all(model.geom(i).name == self.model.geom(i).name for i in self._tip_ids)
            and all(model.actuator(i).name == self.model.actuator(i).name
                    for i in self._actuator.values())
            and np.array_equal(model.sensor_adr, self.model.sensor_adr)
        )
        if not same:
            raise RobotError("the robot's sites, geoms, actuators or sensors moved in the new "
                             "model")
        self.close()
        self.model, self.data = model, data
        self._ik = self._make_ik(model)

    @staticmethod
    def _make_ik(model: mujoco.MjModel) -> dict[str, DampedGaussNewton]:
        return {
            f.name: DampedGaussNewton(model, dual_arm.tip_site(f.name),
                                      dual_arm.finger_joint_names(f))
            for arm in dual_arm.ARMS
            for f in arm.fingers
        }

    def close(self) -> None:
        for renderer in self._renderers.values():
            renderer.close()
        self._renderers.clear()

    # Internals ------------------------------------------------------------------------
    def _control_step(self) -> None:
        t = self.time_s
        for group, reference in self._references.items():
            for joint, value in zip(self._groups[group], reference(t), strict=True):
                self.data.ctrl[self._actuator[joint]] = value
        for fingertip, (setpoint, law) in self._impedance.items():
            axis = np.asarray(setpoint.axis, dtype=float)
            offset = law.update(float(self._forces[fingertip] @ axis))
            q = self._finger_q[fingertip] + self._finger_jz[fingertip] @ (axis * offset)
            finger = self._finger(fingertip)
            for joint, value in zip(dual_arm.finger_joint_names(finger), q, strict=True):
                self.data.ctrl[self._actuator[joint]] = value

    def _read_force_sensors(self) -> None:
        reading = self.data.sensordata[self._ft_adr] - self._ft_tare
        if self._force_noise_n > 0:
            reading += self._force_rng.normal(0.0, self._force_noise_n, reading.shape)
        frames = self.data.site_xmat[self._ft_site].reshape(-1, 3, 3)
        flex = self._flex_contact_forces()
        for k, force in enumerate(self._forces.values()):
            force[:] = flex[k] - frames[k] @ reading[k]

    def _flex_contact_forces(self) -> np.ndarray:
        """Forces on each tip (world frame) from contacts with the sheet, which MuJoCo's force
        sensor leaves out (``mj_rnePostConstraint`` skips every contact involving a flex)."""
        forces = np.zeros((len(self._tip_index), 3))
        ncon = self.data.ncon
        if ncon == 0:
            return forces
        contacts = self.data.contact
        geoms, flexes = contacts.geom[:ncon], contacts.flex[:ncon]
        touching = np.isin(geoms, self._tip_ids).any(axis=1) & (flexes >= 0).any(axis=1)
        for i in np.flatnonzero(touching):
            side = 0 if int(geoms[i, 0]) in self._tip_index else 1
            mujoco.mj_contactForce(self.model, self.data, int(i), self._force_buffer)
            world = contacts.frame[i].reshape(3, 3).T @ self._force_buffer[:3]
            forces[self._tip_index[int(geoms[i, side])]] += -world if side == 0 else world
        return forces

    def _solve_hand(self, arm: dual_arm.Arm) -> None:
        active = [f.name for f in arm.fingers if f.name in self._targets]
        sliders = dual_arm.slider_names(arm)
        if active and arm.name not in self._held_arms:
            yaw = float(self.data.ctrl[self._actuator[dual_arm.wrist_names(arm)[0]]])
            c, s = np.cos(yaw), np.sin(yaw)
            turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
            offset = {f: turn @ self._rest_offset[f] for f in active}
            wrist = np.mean([self._targets[f] - offset[f] for f in active], axis=0)
            spread = max(
                float(np.linalg.norm((self._targets[f] - offset[f] - wrist)[:2])) for f in active
            )
            rest_height = -min(self._rest_offset[f][2] for f in active)
            reach = 0.9 * rest_height
            wrist[2] += np.sqrt(max(reach**2 - spread**2, (0.5 * reach) ** 2)) - rest_height
            current = np.array([self.data.ctrl[self._actuator[j]] for j in sliders])
            step = wrist - current
            limit = WRIST_SPEED_M_S * self._decision
            if np.linalg.norm(step) > limit:
                step *= limit / np.linalg.norm(step)
            self._wrist_pending[arm.name] = np.linalg.norm(step) < np.linalg.norm(wrist - current)
            for joint, value in zip(sliders, current + step, strict=True):
                self.data.ctrl[self._actuator[joint]] = value
        qpos = self.data.qpos.copy()
        for joint in self.joint_names():
            qpos[self._qpos[joint]] = self.data.ctrl[self._actuator[joint]]
        for fingertip in active:
            finger = self._finger(fingertip)
            self._finger_q.setdefault(fingertip, np.radians(finger.rest_deg))
            solver = self._ik[fingertip]
            qpos[solver.qpos_index] = self._finger_q[fingertip]
            result = solver.solve(qpos, self._targets[fingertip], weights=IkWeights())
            self.ik_solves += 1
            self._finger_q[fingertip] = result.q
            self._finger_jz[fingertip] = np.linalg.pinv(result.jacobian)
            impedance = self._impedance.get(fingertip)
            offset = impedance[1].offset_m if impedance else 0.0
            axis = np.asarray(impedance[0].axis) if impedance else np.zeros(3)
            q = result.q + self._finger_jz[fingertip] @ (axis * offset)
            for joint, value in zip(dual_arm.finger_joint_names(finger), q, strict=True):
                self.data.ctrl[self._actuator[joint]] = value

    def _rest_offsets(self) -> dict[str, np.ndarray]:
        """Each fingertip relative to its wrist, in the rest posture and wrist at zero."""
        scratch = mujoco.MjData(self.model)
        scratch.qpos[:] = self.data.qpos
        for arm in dual_arm.ARMS:
            for finger in arm.fingers:
                for joint, value in zip(dual_arm.finger_joint_names(finger),
                                        np.radians(finger.rest_deg), strict=True):
                    scratch.qpos[self._qpos[joint]] = value
            for joint in dual_arm.wrist_names(arm):
                scratch.qpos[self._qpos[joint]] = 0.0
        mujoco.mj_kinematics(self.model, scratch)
        return {
            f: scratch.site_xpos[self._tip_site[f]]
            - np.array([scratch.qpos[self._qpos[j]] for j in dual_arm.slider_names(self._arm_of(f))])
            for f in dual_arm.FINGERTIPS
        }

    def _arm_of(self, fingertip: str) -> dual_arm.Arm:
        for arm in dual_arm.ARMS:
            if any(f.name == fingertip for f in arm.fingers):
                return arm
        raise RobotError(f"unknown fingertip {fingertip!r}; fingertips: {dual_arm.FINGERTIPS}")

    def _finger(self, fingertip: str) -> dual_arm.Finger:
        arm = self._arm_of(fingertip)
        return next(f for f in arm.fingers if f.name == fingertip)

    def _site(self, fingertip: str) -> int:
        if fingertip not in self._tip_site:
            raise RobotError(f"unknown fingertip {fingertip!r}; fingertips: {dual_arm.FINGERTIPS}")
        return self._tip_site[fingertip]

    def _camera(self, camera: str) -> CameraSpec:
        if camera not in self._cameras:
            raise RobotError(f"unknown camera {camera!r}; cameras: {sorted(self._cameras)}")
        return self._cameras[camera]

    def _renderer(self, spec: CameraSpec) -> mujoco.Renderer:
        key = (spec.width, spec.height)
        if key not in self._renderers:
            self._renderers[key] = mujoco.Renderer(self.model, spec.height, spec.width)
        return self._renderers[key]
