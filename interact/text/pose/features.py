"""The body frame of a batch of poses and the quantities posecodes compare (after PoseScript).

Input: joints (B, J, 3) in the WORLD frame (+Z up, metres); the first 22 are SMPL's body joints.
The body's own axes come from the pose (`interact.body.facing`), never from a fixed world axis:
  left    = hips + shoulders, right -> left
  up      = pelvis -> neck, made orthogonal to `left`        (the torso's long axis)
  forward = left x up                                        (the chest normal)
  forward_h = forward flattened onto the floor plane (the heading)
The floor is the lowest joint (so a pose is judged the same wherever it stands); distances scale
with the body's leg length (1.0 for a 0.78 m SMPL-sized leg).

`QUANTITIES[name] = Quantity(fn(F, side), unit, memo)`: each a (B,) measurement of the pose, in
degrees ("deg"), a cosine ("cos") or metres ("m"); the unit sets the soft comparison's
temperature and whether thresholds scale with the body.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Callable

import torch

from interact.body.facing import across, forward
from interact.body.parts_vocab import OTHER, SIDES
from interact.body.skeleton import SMPL_JOINT

JOINT = SMPL_JOINT
_LIMB_JOINTS = ("hip", "knee", "ankle", "foot", "shoulder", "elbow", "wrist")
SIDE_JOINT = {s: {k: JOINT[f"{s}_{k}"] for k in _LIMB_JOINTS} for s in SIDES}

# the two segments of each leg, hip to knee and knee to ankle: their lengths set the body's scale
_LEG_TOPS = [SIDE_JOINT[s][k] for s in SIDES for k in ("hip", "knee")]
_LEG_ENDS = [SIDE_JOINT[s][k] for s in SIDES for k in ("knee", "ankle")]

# temperatures of the soft comparisons
T_ANG = 7.0   # degrees
T_COS = 0.07  # cosines
T_DIST = 0.03  # metres (scaled by body size)


def unit(v: torch.Tensor) -> torch.Tensor:
    return v / (v.pow(2).sum(-1, keepdim=True) + 1e-10).sqrt()


def norm(v: torch.Tensor) -> torch.Tensor:
    return (v.pow(2).sum(-1) + 1e-10).sqrt()


def angle(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Angle between vectors in degrees, smooth everywhere (atan2 of |a x b| and a.b)."""
    c = norm(torch.cross(a, b, dim=-1))
    d = (a * b).sum(-1)
    return torch.rad2deg(torch.atan2(c, d))


def dot(a, b):
    return (a * b).sum(-1)


class Features:
    """The body frame and derived quantities of a batch of poses, computed once and cached."""

    def __init__(self, joints: torch.Tensor):
        if joints.dim() == 2:
            joints = joints[None]
        if joints.dim() != 3 or joints.shape[1] < 22 or joints.shape[2] != 3:
            from interact.errors import InteractError

            raise InteractError(f"posecodes need joints of shape (B, J>=22, 3), got {tuple(joints.shape)}")
        j = joints[:, :22].float()
        self.j = j
        self.B = j.shape[0]
        J = JOINT
        self._across = across(j, J)
        self.left = unit(self._across)
        spine = j[:, J["neck"]] - j[:, J["pelvis"]]
        spine = spine - (spine * self.left).sum(-1, keepdim=True) * self.left
        self.up = unit(spine)
        self.forward = forward(self.left, self.up)
        self._cache: dict = {}

    # --- what only some quantities read: worked out on first use -------------------------------
    @cached_property
    def forward_h(self) -> torch.Tensor:
        """The heading: `forward` flattened onto the floor (from `left` flattened)."""
        flat = torch.cat([self._across[:, :2], torch.zeros_like(self._across[:, 2:])], 1)
        return forward(unit(flat))

    @cached_property
    def floor(self) -> torch.Tensor:
        """(B,) the lowest joint's height."""
        return self.j[..., 2].amin(1)

    @cached_property
    def scale(self) -> torch.Tensor:
        """(B,) the body's leg length over an SMPL-sized leg's 0.78 m (no gradient)."""
        with torch.no_grad():
            return norm(self.j[:, _LEG_TOPS] - self.j[:, _LEG_ENDS]).sum(1) / 2 / 0.78

    # --- small functions ---------------------------------------------------------------------
    def p(self, joint: int | str) -> torch.Tensor:
        return self.j[:, JOINT[joint] if isinstance(joint, str) else joint]

    def s(self, side: str, joint: str) -> torch.Tensor:
        """A limb joint of one side: `F.s("left", "wrist")`."""
        return self.j[:, SIDE_JOINT[side][joint]]

    def z(self, joint: int | str) -> torch.Tensor:
        """Height of a joint above the floor (the lowest joint)."""
        return self.p(joint)[:, 2] - self.floor

    def side_dir(self, side: str) -> torch.Tensor:
        return self.left if side == "left" else -self.left

    def m(self, metres: float) -> torch.Tensor:
        """A distance threshold scaled to this body's size, (B,)."""
        return self.scale * metres

    def td(self) -> torch.Tensor:
        return self.scale * T_DIST

    def memo(self, key, fn):
        if key not in self._cache:
            self._cache[key] = fn()
        return self._cache[key]


@dataclass(frozen=True)
class Quantity:
    fn: Callable[[Features, str | None], torch.Tensor]
    unit: str           # "deg" | "cos" | "m"
    memo: bool = False  # shared by several posecodes: computed once per Features


def _offset(F_: Features, v: torch.Tensor, metres: float) -> torch.Tensor:
    return v * F_.m(metres)[:, None]


# name -> how to measure it; `s` is the side of a sided quantity (None for the others)
QUANTITIES: dict[str, Quantity] = {
    # joint angles
    "knee_angle": Quantity(lambda F_, s: angle(F_.s(s, "hip") - F_.s(s, "knee"), F_.s(s, "ankle") - F_.s(s, "knee")), "deg", True),
    "elbow_angle": Quantity(lambda F_, s: angle(F_.s(s, "shoulder") - F_.s(s, "elbow"), F_.s(s, "wrist") - F_.s(s, "elbow")), "deg", True),
    # between the torso's long axis and the thigh: 180 standing, 90 sitting
    "hip_angle": Quantity(lambda F_, s: angle(F_.up, F_.s(s, "knee") - F_.s(s, "hip")), "deg", True),
    # limb directions (unit vectors, memoised) and their components
    "arm_dir": Quantity(lambda F_, s: unit(F_.s(s, "wrist") - F_.s(s, "shoulder")), "cos", True),
    "thigh_dir": Quantity(lambda F_, s: unit(F_.s(s, "knee") - F_.s(s, "hip")), "cos", True),
    "shin_dir": Quantity(lambda F_, s: unit(F_.s(s, "ankle") - F_.s(s, "knee")), "cos", True),
    "arm_up": Quantity(lambda F_, s: quantity(F_, "arm_dir", s)[:, 2], "cos"),
    "arm_forward": Quantity(lambda F_, s: dot(quantity(F_, "arm_dir", s), F_.forward), "cos"),
    "arm_outward": Quantity(lambda F_, s: dot(quantity(F_, "arm_dir", s), F_.side_dir(s)), "cos"),
    "thigh_up": Quantity(lambda F_, s: quantity(F_, "thigh_dir", s)[:, 2], "cos"),
    "shin_up": Quantity(lambda F_, s: quantity(F_, "shin_dir", s)[:, 2], "cos"),
    # heights above the floor
    "foot_height": Quantity(lambda F_, s: torch.minimum(F_.z(SIDE_JOINT[s]["ankle"]), F_.z(SIDE_JOINT[s]["foot"])), "m", True),
    "knee_height": Quantity(lambda F_, s: F_.z(SIDE_JOINT[s]["knee"]), "m"),
    "wrist_height": Quantity(lambda F_, s: F_.z(SIDE_JOINT[s]["wrist"]), "m"),
    "pelvis_height": Quantity(lambda F_, s: F_.z("pelvis"), "m"),
    "head_height": Quantity(lambda F_, s: F_.z("head"), "m"),
    # hand positions relative to the body
    "wrist_over_head": Quantity(lambda F_, s: F_.s(s, "wrist")[:, 2] - F_.p("head")[:, 2], "m"),
    "wrist_over_shoulder": Quantity(lambda F_, s: F_.s(s, "wrist")[:, 2] - F_.s(s, "shoulder")[:, 2], "m"),
    "wrist_over_pelvis": Quantity(lambda F_, s: F_.s(s, "wrist")[:, 2] - F_.p("pelvis")[:, 2], "m"),
    "wrist_over_neck": Quantity(lambda F_, s: F_.s(s, "wrist")[:, 2] - F_.p("neck")[:, 2], "m"),
    "wrist_over_spine1": Quantity(lambda F_, s: F_.s(s, "wrist")[:, 2] - F_.p("spine1")[:, 2], "m"),
    "wrist_ahead_of_chest": Quantity(lambda F_, s: dot(F_.s(s, "wrist") - F_.p("spine3"), F_.forward), "m"),
    "wrist_ahead_of_belly": Quantity(lambda F_, s: dot(F_.s(s, "wrist") - F_.p("spine2"), F_.forward), "m"),
    "wrist_outward": Quantity(lambda F_, s: dot(F_.s(s, "wrist") - F_.s(s, "shoulder"), F_.side_dir(s)), "m"),
    "wrist_across": Quantity(lambda F_, s: dot(F_.s(s, "wrist") - F_.p("spine3"), F_.side_dir(s)), "m"),
    "wrist_to_head": Quantity(lambda F_, s: norm(F_.s(s, "wrist") - F_.p("head")), "m"),
    "wrist_to_hip": Quantity(lambda F_, s: norm(F_.s(s, "wrist") - (
        F_.s(s, "hip") + _offset(F_, F_.side_dir(s), 0.09) + _offset(F_, F_.up, 0.10))), "m"),
    "wrist_to_knee": Quantity(lambda F_, s: norm(F_.s(s, "wrist") - F_.s(s, "knee")), "m"),
    "wrist_to_thigh": Quantity(lambda F_, s: norm(F_.s(s, "wrist") - 0.5 * (F_.s(s, "hip") + F_.s(s, "knee"))), "m"),
    "wrist_to_ankle": Quantity(lambda F_, s: norm(F_.s(s, "wrist") - F_.s(s, "ankle")), "m"),
    "wrist_to_crown": Quantity(lambda F_, s: norm(F_.s(s, "wrist") - (F_.p("head") + _offset(F_, F_.up, 0.10))), "m"),
    "wrist_to_chest_front": Quantity(lambda F_, s: norm(F_.s(s, "wrist") - (
        F_.p("spine3") + _offset(F_, F_.forward, 0.20))), "m"),
    "wrist_to_other_elbow": Quantity(lambda F_, s: norm(F_.s(s, "wrist") - F_.s(OTHER[s], "elbow")), "m"),
    # legs
    "knee_over_other": Quantity(lambda F_, s: F_.s(s, "knee")[:, 2] - F_.s(OTHER[s], "knee")[:, 2], "m"),
    "knee_over_hip": Quantity(lambda F_, s: F_.s(s, "knee")[:, 2] - F_.s(s, "hip")[:, 2], "m"),
    "ankle_ahead": Quantity(lambda F_, s: dot(F_.s(s, "ankle") - F_.p("pelvis"), F_.forward_h), "m"),
    # two-sided distances
    "hands_apart": Quantity(lambda F_, s: norm(F_.p("left_wrist") - F_.p("right_wrist")), "m"),
    "feet_apart": Quantity(lambda F_, s: norm(F_.p("left_ankle") - F_.p("right_ankle")), "m"),
    "knees_apart": Quantity(lambda F_, s: norm(F_.p("left_knee") - F_.p("right_knee")), "m"),
    # the torso
    "torso_up": Quantity(lambda F_, s: F_.up[:, 2], "cos"),
    "torso_lean": Quantity(lambda F_, s: dot(F_.up, F_.forward_h), "cos"),
    "head_up": Quantity(lambda F_, s: dot(unit(F_.p("head") - F_.p("neck")), F_.up), "cos"),
    "chest_up": Quantity(lambda F_, s: F_.forward[:, 2], "cos"),
    # the side `s` faces down (lying on it)
    "side_down": Quantity(lambda F_, s: F_.left[:, 2] * (1.0 if s == "right" else -1.0), "cos"),
}


def quantity(F_: Features, name: str, side: str | None = None) -> torch.Tensor:
    """The (B,) value of a quantity for one side (memoised where the table says so)."""
    q = QUANTITIES[name]
    if q.memo:
        return F_.memo((name, side), lambda: q.fn(F_, side))
    return q.fn(F_, side)


def threshold(F_: Features, name: str, t: float):
    """(threshold, temperature) of a comparison on quantity `name`: metres scale with the body."""
    u = QUANTITIES[name].unit
    if u == "m":
        return F_.m(t), F_.td()
    return t, T_ANG if u == "deg" else T_COS
