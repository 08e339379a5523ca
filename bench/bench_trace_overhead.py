"""What ``--trace`` and ``--live`` cost, as a ratio against a plain run in the same session,
and how big the trace of a run is. Times are CPU seconds of the process, not wall time, so
that other jobs on a shared machine do not blur the ratio.

With ``--task NAME`` it runs a shipped task through ``paperhand.session.run`` (the real worlds).
Without, it runs a stand-in: a two-finger MuJoCo hand (1 kHz steps, 100 Hz ticks, a 320x240
camera) sweeping over a pile of 20 cards, ticked by a 16-node tree. The stand-in is for
measuring the observers only: its physics cost per tick is close to a card-stack world's.

    python bench/bench_trace_overhead.py --duration 10 --repeats 3
    python bench/bench_trace_overhead.py --task sheet-separation --set sheets=1 --repeats 3
"""

from __future__ import annotations

import argparse
import io
import math
import statistics
import tempfile
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np
import py_trees
from py_trees.common import Status
from rich.console import Console

from paperhand.behaviours.base import Primitive
from paperhand.behaviours.context import RunContext
from paperhand.behaviours.sim_timeout import SimTimeout
from paperhand.params import Params
from paperhand.robots.interface import CameraIntrinsics, Frame, HandArm, Pose
from paperhand.sheet import SheetSpec
from paperhand.tasks.runner import run_tree
from paperhand.trace.reader import read_trace
from paperhand.trace.writer import TraceWriter
from paperhand.views.live import LiveView

CARDS = 20
SCENE = """
<mujoco>
  <option timestep="0.001" integrator="implicitfast"/>
  <default><joint armature="0.001" damping="0.05"/></default>
  <visual><quality offsamples="0"/></visual>
  <worldbody>
    <light pos="0 0 1" castshadow="false"/>
    <geom type="plane" size="0.3 0.3 0.01" rgba="0.8 0.8 0.8 1"/>
    <camera name="top" pos="0.06 0 0.45" xyaxes="1 0 0 0 1 0"/>
    {cards}
    {fingers}
  </worldbody>
  <actuator>{actuators}</actuator>
  <sensor>{sensors}</sensor>
</mujoco>
"""
FINGER = """
<body name="{name}" pos="{x} -0.05 0.13" euler="0 90 0">
  <joint name="{name}_mp" type="hinge" axis="0 1 0" range="-1.2 1.2"/>
  <geom type="capsule" fromto="0 0 0 0.065 0 0" size="0.006"/>
  <body pos="0.065 0 0">
    <joint name="{name}_ip" type="hinge" axis="0 1 0" range="0 1.9"/>
    <geom type="capsule" fromto="0 0 0 0.055 0 0" size="0.006"/>
    <site name="{name}_tip" pos="0.055 0 0"/>
  </body>
</body>
"""
CARD = ('<body pos="0.06 0 {z}"><freejoint/>'
        '<geom type="box" size="0.0455 0.0275 0.0004" mass="0.0015"/></body>')


class StandInHand(HandArm):
    """Two position-controlled fingers over a card pile; one camera."""

    def __init__(self, image_size: tuple[int, int] = (320, 240)) -> None:
        import mujoco  # after paperhand, which chose the GL backend

        fingers = ("feed", "return")
        xml = SCENE.format(
            cards="".join(CARD.format(z=0.0005 + 0.0009 * i) for i in range(CARDS)),
            fingers="".join(FINGER.format(name=f, x=0.12 * i) for i, f in enumerate(fingers)),
            actuators="".join(f'<position joint="{f}_{j}" kp="5"/>'
                              for f in fingers for j in ("mp", "ip")),
            sensors="".join(f'<force site="{f}_tip"/>' for f in fingers),
        )
        self.model = mujoco.MjModel.from_xml_string(xml)
        self.data = mujoco.MjData(self.model)
        self._fingers = fingers
        self._joints = [f"{f}_{j}" for f in fingers for j in ("mp", "ip")]
        self._qpos = [self.model.joint(j).qposadr[0] for j in self._joints]
        self._reference: Callable[[float], np.ndarray] = lambda t: np.zeros(4)
        width, height = image_size
        self._renderer = mujoco.Renderer(self.model, height, width)

    @property
    def name(self) -> str:
        return "stand-in-hand"

    @property
    def time_s(self) -> float:
        return float(self.data.time)

    @property
    def decision_period_s(self) -> float:
        return 0.01

    @property
    def control_period_s(self) -> float:
        return 0.001

    def advance(self) -> None:
        import mujoco

        for _ in range(10):
            self.data.ctrl[:] = self._reference(self.data.time)
            mujoco.mj_step(self.model, self.data)

    def describe(self) -> Mapping[str, Sequence[str]]:
        return {"joints": self._joints, "groups": ("fingers",), "fingertips": self._fingers,
                "cameras": ("top",)}

    def joint_names(self, group: str | None = None) -> list[str]:
        return list(self._joints)

    def joint_positions(self, group: str | None = None) -> np.ndarray:
        return self.data.qpos[self._qpos].copy()

    def joint_velocities(self, group: str | None = None) -> np.ndarray:
        return np.array([self.data.qvel[self.model.joint(j).dofadr[0]] for j in self._joints])

    def joint_torques(self, group: str | None = None) -> np.ndarray:
        return self.data.actuator_force.copy()

    def set_joint_targets(self, group: str, targets: np.ndarray) -> None:
        self._reference = lambda t: np.asarray(targets, dtype=float)

    def set_joint_reference(self, group: str, reference: Callable[[float], np.ndarray]) -> None:
        self._reference = reference

    def fingertip_pose(self, fingertip: str) -> Pose:
        return Pose(self.data.site(f"{fingertip}_tip").xpos.copy())

    def fingertip_force(self, fingertip: str) -> np.ndarray:
        index = self._fingers.index(fingertip)
        return self.data.sensordata[3 * index:3 * index + 3].copy()

    def camera_frame(self, camera: str) -> Frame:
        import mujoco

        self._renderer.update_scene(self.data, camera=camera)
        self._renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        rgb = self._renderer.render()
        height, width = rgb.shape[:2]
        intrinsics = CameraIntrinsics(width, height, 300.0, 300.0, width / 2, height / 2,
                                      Pose(np.zeros(3)))
        return Frame(camera, self.time_s, rgb, intrinsics)


class SwingParams(Params):
    duration_s: float = 1.0
    amplitude_rad: float = 0.3


class Swing(Primitive[SwingParams]):
    """Sweep both fingers on a sinusoid (8π rad/s) for a while."""

    def start(self) -> None:
        amplitude = self.params.amplitude_rad
        self.robot.set_joint_reference(
            "fingers", lambda t: np.array([0.6, 0.8, 0.6, 0.8]) + amplitude * math.sin(8 * math.pi * t))

    def step(self) -> Status:
        elapsed = self.now - self.started_at
        self.context.signal("sheets_in_view", 1.0 + (int(elapsed * 4) % 2))
        self.feedback_message = f"{elapsed:.2f} s of {self.params.duration_s:g} s"
        return Status.SUCCESS if elapsed >= self.params.duration_s else Status.RUNNING


def stand_in_tree(duration_s: float) -> py_trees.trees.BehaviourTree:
    steps = [
        py_trees.decorators.Retry(
            f"retry {i}", SimTimeout(f"timeout {i}", Swing(f"swing {i}", SwingParams(
                duration_s=duration_s / 5)), duration_s), 2)
        for i in range(5)
    ]
    return py_trees.trees.BehaviourTree(py_trees.composites.Sequence("stand-in", True, steps))


class _Timed:
    """Wraps an observer and adds up the time spent inside its calls."""

    def __init__(self, observer: object, clock: list[float]) -> None:
        self.observer = observer
        self.clock = clock

    def _call(self, method: str, *args: object) -> None:
        start = time.perf_counter()
        getattr(self.observer, method)(*args)
        self.clock[0] += time.perf_counter() - start

    def started(self, *args: object) -> None:
        self._call("started", *args)

    def ticked(self, *args: object) -> None:
        self._call("ticked", *args)

    def finished(self, *args: object) -> None:
        self._call("finished", *args)


def _folder_bytes(folder: Path) -> tuple[int, int]:
    trace = folder / "trace.jsonl"
    frames = sum(p.stat().st_size for p in (folder / "frames").rglob("*") if p.is_file())
    return (trace.stat().st_size if trace.exists() else 0), frames


def stand_in_run(duration_s: float, observers: list) -> float:
    """CPU seconds of this process for one run (robust to other jobs on the machine)."""
    robot = StandInHand()
    context = RunContext(robot=robot, sheet=SheetSpec.square())
    start = time.process_time()
    run_tree(stand_in_tree(duration_s), context, duration_s + 1.0, "stand-in", observers)
    for observer in observers:
        observer.finished({"status": "done"})
    return time.process_time() - start


def task_run(task: str, overrides: dict[str, str], observers: list, folder: Path) -> float:
    from paperhand.session import run

    start = time.process_time()
    run(task, 0, folder, overrides, observers=lambda _: observers)
    return time.process_time() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", help="a shipped task to run instead of the stand-in")
    parser.add_argument("--duration", type=float, default=10.0, help="stand-in run, robot s")
    parser.add_argument("--set", action="append", default=[], metavar="K=V",
                        help="task parameter override, as paperhand run --set")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--frame-rate", type=float, default=5.0)
    args = parser.parse_args()
    configs: dict[str, Callable[[Path], list]] = {
        "plain": lambda folder: [],
        "trace": lambda folder: [TraceWriter(folder, frame_rate_hz=args.frame_rate)],
        "live": lambda folder: [LiveView(Console(file=io.StringIO(), force_terminal=True))],
    }
    walls: dict[str, list[float]] = {name: [] for name in configs}
    inside: dict[str, list[float]] = {name: [] for name in configs}
    sizes: list[tuple[int, int]] = []
    with tempfile.TemporaryDirectory() as scratch:
        for repeat in range(args.repeats):
            for name, make in configs.items():
                folder = Path(scratch) / f"{name}-{repeat}"
                clock = [0.0]
                observers = [_Timed(observer, clock) for observer in make(folder)]
                if args.task:
                    overrides = dict(item.split("=", 1) for item in args.set)
                    walls[name].append(task_run(args.task, overrides, observers, folder))
                else:
                    walls[name].append(stand_in_run(args.duration, observers))
                inside[name].append(clock[0])
                if name == "trace":
                    sizes.append(_folder_bytes(folder))
                    sim_s = read_trace(folder).times[-1]
    plain = statistics.median(walls["plain"])
    print(f"{args.task or f'stand-in, {args.duration:g} s of robot time'}: "
          f"{args.repeats} repeats, medians")
    print("  whole-run CPU time (noisy on a shared machine), and wall time inside the observers:")
    for name, values in walls.items():
        observed = statistics.median(inside[name])
        print(f"  {name:6s} {statistics.median(values):7.3f} s CPU   "
              f"ratio {statistics.median(values) / plain:5.3f}   "
              f"(all: {', '.join(f'{v:.3f}' for v in values)})   "
              f"inside observers {observed:6.3f} s = {1 + observed / plain:5.3f} x plain")
    jsonl, frames = sizes[-1]
    print(f"  trace of {sim_s:.1f} s of robot time: {jsonl / 1e3:.1f} kB trace.jsonl + "
          f"{frames / 1e3:.1f} kB frames at {args.frame_rate:g} Hz "
          f"({(jsonl + frames) / 1e3 * 30 / sim_s:.0f} kB per 30 s)")


if __name__ == "__main__":
    main()
