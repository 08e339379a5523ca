"""The pinch: it catches a corner only when the fingertip touches the sheet within reach of it,
holds the corner at the fingertip with no offset, and slips above friction × grip force."""

import mujoco
import numpy as np
import pytest

from paperhand.robots import dual_arm
from paperhand.sheet import SheetSpec
from paperhand.world.paper_sheet import compile_model, sheet_assets, sheet_body
from paperhand.world.pinch import PinchModel, PinchRule, pinch_equalities_xml
from paperhand.world.sheet_mesh import lattice

SIDE_M = 0.06
STIFF = f'solimp="{dual_arm.CONTACT_SOLIMP}" solref="{dual_arm.CONTACT_SOLREF}"'


class Scene:
    """A small sheet on a table and one fingertip on three position-controlled sliders."""

    def __init__(self, rule: PinchRule) -> None:
        sheet = SheetSpec.square(SIDE_M * 1000)
        mesh = lattice((SIDE_M, SIDE_M), 0.01)
        self.corner = 0  # the sheet's A corner, at the origin
        sliders = "".join(
            f'<joint name="{a}" type="slide" axis="{v}" damping="5"/>'
            for a, v in (("x", "1 0 0"), ("y", "0 1 0"), ("z", "0 0 1")))
        actuators = "".join(f'<position joint="{a}" kp="2000" kv="60"/>' for a in "xyz")
        xml = f"""<mujoco><option timestep="0.001" integrator="discrete" solver="Newton"
          cone="elliptic" impratio="10"/>
          <asset>{sheet_assets(sheet)}</asset><worldbody>
          <geom name="table" type="plane" size="0.2 0.2 0.01" priority="1" {STIFF}/>
          <body name="m2_tip_body" pos="0 0 0" gravcomp="1">{sliders}
            <geom name="tip" type="sphere" size="{dual_arm.TIP_RADIUS_M}" mass="0.05"
              priority="2" friction="1.5 0.005 0.0001" {STIFF}/></body>
          {sheet_body(sheet, np.array([0.0, 0.0, 0.0002]), 0.0, mesh)}
          </worldbody>
          <equality>{pinch_equalities_xml(["m2"], {"A": "paper_0"})}</equality>
          <actuator>{actuators}</actuator></mujoco>"""
        self.model = compile_model(xml)
        self.data = mujoco.MjData(self.model)
        tip = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, "tip")
        vert0 = int(self.model.flex_vertadr[0])
        self.pinch = PinchModel(self.model, 0, {"A": vert0 + self.corner}, {"m2": tip}, rule)
        self.data.qpos[:3] = self.data.ctrl[:] = (0.0, 0.0, 0.03)

    def move_to(self, target: np.ndarray, seconds: float) -> None:
        """Straight to ``target`` at 20 mm/s (faster, a fingertip tunnels through paper), then
        wait out the rest of ``seconds``."""
        start = self.data.ctrl.copy()
        steps = round(seconds / self.model.opt.timestep)
        travel = max(1, round(np.linalg.norm(target - start) / 0.02 / self.model.opt.timestep))
        for k in range(max(steps, travel)):
            self.data.ctrl[:] = start + (target - start) * min(1.0, (k + 1) / travel)
            mujoco.mj_step(self.model, self.data)
            self.pinch.after_step(self.data)

    @property
    def tip(self) -> np.ndarray:
        return self.data.xpos[mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY,
                                                "m2_tip_body")].copy()

    @property
    def corner_position(self) -> np.ndarray:
        return self.data.flexvert_xpos[self.corner].copy()


def _press_and_close(scene: Scene, xy: tuple[float, float], depth_m: float = 0.0012) -> None:
    """Press at ``xy``, close the pinch and lift, as ``curve_and_insert`` does."""
    above = np.array([*xy, 0.02])
    scene.move_to(above, 0.3)
    scene.move_to(np.array([*xy, dual_arm.TIP_RADIUS_M + 0.0004 - depth_m]), 0.4)
    scene.pinch.command("m2", True, scene.data)
    scene.move_to(np.array([*xy, 0.03]), 0.6)


def test_a_pressing_fingertip_near_the_corner_catches_it_and_holds_it_at_the_fingertip():
    scene = Scene(PinchRule())
    _press_and_close(scene, (0.006, 0.006))
    assert scene.pinch.holding == {"m2": "A"}
    held = scene.corner_position
    assert held[2] > 0.015, "the corner comes up with the fingertip"
    gap = np.linalg.norm(held - scene.tip) - dual_arm.TIP_RADIUS_M
    assert abs(gap) < 0.001, f"held {gap * 1000:.2f} mm off the fingertip's surface"


@pytest.mark.parametrize("xy, depth_m, why", [
    ((0.025, 0.025), 0.0012, "pressing 35 mm from the corner, beyond the 12 mm reach"),
    ((0.006, 0.006), -0.003, "3 mm above the sheet, touching nothing"),
])
def test_the_pinch_catches_nothing_it_does_not_touch_within_reach(xy, depth_m, why):
    scene = Scene(PinchRule())
    _press_and_close(scene, xy, depth_m)
    assert scene.pinch.holding == {}, why
    assert scene.corner_position[2] < 0.002, why


@pytest.mark.parametrize("grip_n, slips", [(3.0, False), (0.6, True)])
def test_the_pinch_slips_when_the_pull_beats_friction_times_grip(grip_n, slips):
    scene = Scene(PinchRule(grip_force_n=grip_n, friction=1.0))
    _press_and_close(scene, (0.006, 0.006))
    assert scene.pinch.holding == {"m2": "A"}
    corner_body = scene.model.flex_vertbodyid[scene.corner]
    # Test-only pull of 1 N on the corner; lifting the hanging sheet carries about 0.1 N.
    scene.data.xfrc_applied[corner_body, 0] = -1.0
    scene.move_to(np.array([0.006, 0.006, 0.03]), 0.2)
    assert (scene.pinch.holding == {}) == slips
    assert any("slipped" in e for _, _, e in scene.pinch.events) == slips
