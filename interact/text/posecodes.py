"""Posecodes: smooth, differentiable facts about a pose, computed from its joints (after PoseScript).

Input: joints (B, J, 3) in the WORLD frame (+Z up, metres); the first 22 are SMPL's body joints.
The body's own axes come from the pose, never from a fixed world axis:
  left    = hips + shoulders, right -> left
  up      = pelvis -> neck, made orthogonal to `left`        (the torso's long axis)
  forward = left x up                                        (the chest normal)
  left_h, forward_h: the same, flattened onto the floor plane (the heading)
The floor is the lowest joint (so a pose is judged the same wherever it stands); distances scale
with the body's leg length (1.0 for a 0.78 m SMPL-sized leg).

Every posecode is a list of *clauses*, each a logit; the posecode's soft truth is the product of
the clauses' sigmoids, and its loss the sum of their softplus(-logit) (log-barrier, zero gradient
once comfortably true). Whole-body postures are conjunctions of elementary clauses.

    truth(joints)                  -> (B, N) soft truths in [0, 1], columns in `IDS` order
    evaluate(joints, ids)          -> {id: PosecodeValue(value, truth, loss)}
    POSECODES[id]                  -> Posecode(id, kind, side, group, text)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import torch
import torch.nn.functional as F

# SMPL body joint indices
PELVIS, L_HIP, R_HIP, SPINE1, L_KNEE, R_KNEE, SPINE2, L_ANKLE, R_ANKLE, SPINE3 = range(10)
L_FOOT, R_FOOT, NECK, L_COLLAR, R_COLLAR, HEAD, L_SHOULDER, R_SHOULDER = range(10, 18)
L_ELBOW, R_ELBOW, L_WRIST, R_WRIST = range(18, 22)

SIDES = ("left", "right")
_J = {
    "left": dict(hip=L_HIP, knee=L_KNEE, ankle=L_ANKLE, foot=L_FOOT, shoulder=L_SHOULDER, elbow=L_ELBOW, wrist=L_WRIST),
    "right": dict(hip=R_HIP, knee=R_KNEE, ankle=R_ANKLE, foot=R_FOOT, shoulder=R_SHOULDER, elbow=R_ELBOW, wrist=R_WRIST),
}
OTHER = {"left": "right", "right": "left"}

# temperatures of the soft comparisons
T_ANG = 7.0   # degrees
T_COS = 0.07  # cosines
T_DIST = 0.03  # metres (scaled by body size)


def _unit(v: torch.Tensor) -> torch.Tensor:
    return v / (v.pow(2).sum(-1, keepdim=True) + 1e-10).sqrt()


def _norm(v: torch.Tensor) -> torch.Tensor:
    return (v.pow(2).sum(-1) + 1e-10).sqrt()


def _angle(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Angle between vectors in degrees, smooth everywhere (atan2 of |a x b| and a.b)."""
    c = _norm(torch.cross(a, b, dim=-1))
    d = (a * b).sum(-1)
    return torch.rad2deg(torch.atan2(c, d))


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
        z = torch.zeros(3, dtype=j.dtype, device=j.device)
        z[2] = 1.0
        self.world_up = z
        left = (j[:, L_HIP] - j[:, R_HIP]) + (j[:, L_SHOULDER] - j[:, R_SHOULDER])
        self.left = _unit(left)
        spine = j[:, NECK] - j[:, PELVIS]
        spine = spine - (spine * self.left).sum(-1, keepdim=True) * self.left
        self.up = _unit(spine)
        self.forward = torch.cross(self.left, self.up, dim=-1)
        left_h = left.clone()
        left_h = left_h - (left_h @ z)[:, None] * z
        self.left_h = _unit(left_h)
        self.forward_h = torch.cross(self.left_h, z.expand_as(self.left_h), dim=-1)
        self.height = j[..., 2]
        self.floor = j[..., 2].min(dim=1).values
        leg = _norm(j[:, L_HIP] - j[:, L_KNEE]) + _norm(j[:, L_KNEE] - j[:, L_ANKLE])
        leg = leg + _norm(j[:, R_HIP] - j[:, R_KNEE]) + _norm(j[:, R_KNEE] - j[:, R_ANKLE])
        self.scale = (leg / 2 / 0.78).detach()
        self._cache: dict = {}

    # --- small helpers ---------------------------------------------------------------------
    def p(self, idx: int) -> torch.Tensor:
        return self.j[:, idx]

    def z(self, idx: int) -> torch.Tensor:
        """Height of a joint above the floor (the lowest joint)."""
        return self.j[:, idx, 2] - self.floor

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


# soft comparisons -> logits
def gt(v, t, tau):
    return (v - t) / tau


def lt(v, t, tau):
    return (t - v) / tau


@dataclass(frozen=True)
class Posecode:
    """One fact about a pose. `group`: posecodes sharing a group (and side) exclude each other."""

    id: str
    kind: str  # angle | distance | position | orientation | contact | posture
    side: str | None
    group: str | None
    text: str  # canonical caption phrase
    fn: Callable[[Features], tuple[torch.Tensor, list[torch.Tensor]]]
    limbs: tuple[str, ...] = ()


@dataclass
class PosecodeValue:
    value: torch.Tensor  # (B,) the measured quantity (degrees, metres, cosine, or the truth itself)
    truth: torch.Tensor  # (B,) soft truth in [0, 1]
    loss: torch.Tensor  # (B,) sum of softplus(-logit) over clauses; 0 when clearly true


POSECODES: dict[str, Posecode] = {}


def _reg(id, kind, side, group, text, limbs=()):
    def deco(fn):
        POSECODES[id] = Posecode(id, kind, side, group, text, fn, tuple(limbs))
        return fn

    return deco


def clauses(F_: Features, id: str) -> list[torch.Tensor]:
    """The clause logits of a posecode (memoised per Features)."""
    return F_.memo(id, lambda: POSECODES[id].fn(F_))[1]


def _value(F_: Features, id: str) -> torch.Tensor:
    return F_.memo(id, lambda: POSECODES[id].fn(F_))[0]


def _softplus_sum(cl: list[torch.Tensor]) -> torch.Tensor:
    """sum of softplus(-logit) over clauses, as one op on the stacked logits."""
    return F.softplus(-cl[0]) if len(cl) == 1 else F.softplus(-torch.stack(cl)).sum(0)


def _all(F_: Features, *ids: str) -> list[torch.Tensor]:
    out = []
    for i in ids:
        out += clauses(F_, i)
    return out


def _truth_of(cl: list[torch.Tensor]) -> torch.Tensor:
    t = torch.sigmoid(cl[0])
    for c in cl[1:]:
        t = t * torch.sigmoid(c)
    return t


# ============================== quantities ===============================================
def knee_angle(F_, s):
    J = _J[s]
    return F_.memo(("knee", s), lambda: _angle(F_.p(J["hip"]) - F_.p(J["knee"]), F_.p(J["ankle"]) - F_.p(J["knee"])))


def elbow_angle(F_, s):
    J = _J[s]
    return F_.memo(("elbow", s), lambda: _angle(F_.p(J["shoulder"]) - F_.p(J["elbow"]), F_.p(J["wrist"]) - F_.p(J["elbow"])))


def hip_angle(F_, s):
    """Angle between the torso's long axis and the thigh: 180 standing, 90 sitting."""
    J = _J[s]
    return F_.memo(("hip", s), lambda: _angle(F_.up, F_.p(J["knee"]) - F_.p(J["hip"])))


def arm_dir(F_, s):
    J = _J[s]
    return F_.memo(("arm", s), lambda: _unit(F_.p(J["wrist"]) - F_.p(J["shoulder"])))


def upper_arm_dir(F_, s):
    J = _J[s]
    return F_.memo(("uarm", s), lambda: _unit(F_.p(J["elbow"]) - F_.p(J["shoulder"])))


def thigh_dir(F_, s):
    J = _J[s]
    return F_.memo(("thigh", s), lambda: _unit(F_.p(J["knee"]) - F_.p(J["hip"])))


def shin_dir(F_, s):
    J = _J[s]
    return F_.memo(("shin", s), lambda: _unit(F_.p(J["ankle"]) - F_.p(J["knee"])))


def foot_height(F_, s):
    J = _J[s]
    return F_.memo(("fh", s), lambda: torch.minimum(F_.z(J["ankle"]), F_.z(J["foot"])))


def hand_height(F_, s):
    return F_.z(_J[s]["wrist"])


def _dot(a, b):
    return (a * b).sum(-1)


# ============================== elementary posecodes =====================================
for _s in SIDES:

    def _mk(s=_s):
        L = f"{s}_leg"
        A = f"{s}_arm"
        # --- joint angles ---
        @_reg(f"{s}_knee_straight", "angle", s, f"{s}_knee_angle", f"the {s} leg is straight", [L])
        def _(F_):
            v = knee_angle(F_, s)
            return v, [gt(v, 155.0, T_ANG)]

        @_reg(f"{s}_knee_bent", "angle", s, f"{s}_knee_angle", f"the {s} knee is bent", [L])
        def _(F_):
            v = knee_angle(F_, s)
            return v, [lt(v, 135.0, T_ANG)]

        @_reg(f"{s}_knee_right_angle", "angle", s, f"{s}_knee_angle", f"the {s} knee is bent at a right angle", [L])
        def _(F_):
            v = knee_angle(F_, s)
            return v, [gt(v, 70.0, T_ANG), lt(v, 110.0, T_ANG)]

        @_reg(f"{s}_knee_fully_bent", "angle", s, f"{s}_knee_angle", f"the {s} knee is fully bent", [L])
        def _(F_):
            v = knee_angle(F_, s)
            return v, [lt(v, 60.0, T_ANG)]

        @_reg(f"{s}_elbow_straight", "angle", s, f"{s}_elbow_angle", f"the {s} arm is straight", [A])
        def _(F_):
            v = elbow_angle(F_, s)
            return v, [gt(v, 155.0, T_ANG)]

        @_reg(f"{s}_elbow_bent", "angle", s, f"{s}_elbow_angle", f"the {s} elbow is bent", [A])
        def _(F_):
            v = elbow_angle(F_, s)
            return v, [lt(v, 135.0, T_ANG)]

        @_reg(f"{s}_elbow_right_angle", "angle", s, f"{s}_elbow_angle", f"the {s} elbow is bent at a right angle", [A])
        def _(F_):
            v = elbow_angle(F_, s)
            return v, [gt(v, 70.0, T_ANG), lt(v, 110.0, T_ANG)]

        @_reg(f"{s}_hip_straight", "angle", s, f"{s}_hip_angle", f"the {s} hip is straight", [L])
        def _(F_):
            v = hip_angle(F_, s)
            return v, [gt(v, 155.0, T_ANG)]

        @_reg(f"{s}_hip_bent", "angle", s, f"{s}_hip_angle", f"the {s} hip is flexed", [L])
        def _(F_):
            v = hip_angle(F_, s)
            return v, [lt(v, 135.0, T_ANG)]

        @_reg(f"{s}_hip_right_angle", "angle", s, f"{s}_hip_angle", f"the {s} thigh is at a right angle to the torso", [L])
        def _(F_):
            v = hip_angle(F_, s)
            return v, [gt(v, 65.0, T_ANG), lt(v, 115.0, T_ANG)]

        # --- relative positions of the hand ---
        J = _J[s]

        @_reg(f"{s}_hand_above_head", "position", s, f"{s}_hand_height", f"the {s} hand is above the head", [A])
        def _(F_):
            v = F_.p(J["wrist"])[:, 2] - F_.p(HEAD)[:, 2]
            return v, [gt(v, F_.m(0.08), F_.td())]

        @_reg(f"{s}_hand_shoulder_height", "position", s, f"{s}_hand_height", f"the {s} hand is at shoulder height", [A])
        def _(F_):
            v = F_.p(J["wrist"])[:, 2] - F_.p(J["shoulder"])[:, 2]
            return v, [gt(v, -F_.m(0.12), F_.td()), lt(v, F_.m(0.12), F_.td())]

        @_reg(f"{s}_hand_low", "position", s, f"{s}_hand_height", f"the {s} hand is down low, below the hips", [A])
        def _(F_):
            v = F_.p(J["wrist"])[:, 2] - F_.p(PELVIS)[:, 2]
            return v, [lt(v, -F_.m(0.05), F_.td())]

        @_reg(f"{s}_hand_in_front", "position", s, f"{s}_hand_depth", f"the {s} hand is in front of the body", [A])
        def _(F_):
            v = _dot(F_.p(J["wrist"]) - F_.p(SPINE3), F_.forward)
            return v, [gt(v, F_.m(0.30), F_.td())]

        @_reg(f"{s}_hand_behind", "position", s, f"{s}_hand_depth", f"the {s} hand is behind the back", [A])
        def _(F_):
            v = _dot(F_.p(J["wrist"]) - F_.p(SPINE2), F_.forward)
            return v, [lt(v, -F_.m(0.10), F_.td())]

        @_reg(f"{s}_hand_to_side", "position", s, f"{s}_hand_lateral", f"the {s} hand is out to the side", [A])
        def _(F_):
            v = _dot(F_.p(J["wrist"]) - F_.p(J["shoulder"]), F_.side_dir(s))
            return v, [gt(v, F_.m(0.35), F_.td())]

        @_reg(f"{s}_hand_across", "position", s, f"{s}_hand_lateral", f"the {s} hand crosses to the {OTHER[s]} side of the body", [A])
        def _(F_):
            v = _dot(F_.p(J["wrist"]) - F_.p(SPINE3), F_.side_dir(s))
            return v, [lt(v, -F_.m(0.05), F_.td())]

        @_reg(f"{s}_hand_near_face", "position", s, f"{s}_hand_place", f"the {s} hand is near the face", [A])
        def _(F_):
            v = _norm(F_.p(J["wrist"]) - F_.p(HEAD))
            return v, [lt(v, F_.m(0.20), F_.td())]

        @_reg(f"{s}_hand_on_hip", "position", s, f"{s}_hand_place", f"the {s} hand is on the hip", [A])
        def _(F_):
            target = F_.p(J["hip"]) + F_.side_dir(s) * F_.m(0.09)[:, None] + F_.up * F_.m(0.10)[:, None]
            v = _norm(F_.p(J["wrist"]) - target)
            return v, [lt(v, F_.m(0.12), F_.td())]

        @_reg(f"{s}_hand_on_knee", "position", s, f"{s}_hand_place", f"the {s} hand is on the {s} knee", [A])
        def _(F_):
            v = _norm(F_.p(J["wrist"]) - F_.p(J["knee"]))
            return v, [lt(v, F_.m(0.14), F_.td())]

        @_reg(f"{s}_hand_near_foot", "position", s, f"{s}_hand_place", f"the {s} hand touches the {s} foot", [A])
        def _(F_):
            v = _norm(F_.p(J["wrist"]) - F_.p(J["ankle"]))
            return v, [lt(v, F_.m(0.18), F_.td())]

        # --- arm orientations ---
        @_reg(f"{s}_arm_up", "orientation", s, f"{s}_arm_dir", f"the {s} arm points up", [A])
        def _(F_):
            v = arm_dir(F_, s)[:, 2]
            return v, [gt(v, 0.75, T_COS)]

        @_reg(f"{s}_arm_down", "orientation", s, f"{s}_arm_dir", f"the {s} arm hangs down", [A])
        def _(F_):
            v = arm_dir(F_, s)[:, 2]
            return v, [lt(v, -0.8, T_COS)]

        @_reg(f"{s}_arm_horizontal", "orientation", s, f"{s}_arm_elev", f"the {s} arm is horizontal", [A])
        def _(F_):
            v = arm_dir(F_, s)[:, 2]
            return v, [gt(v, -0.3, T_COS), lt(v, 0.3, T_COS)]

        @_reg(f"{s}_arm_forward", "orientation", s, f"{s}_arm_dir", f"the {s} arm points forward", [A])
        def _(F_):
            v = _dot(arm_dir(F_, s), F_.forward)
            return v, [gt(v, 0.8, T_COS)]

        @_reg(f"{s}_arm_sideways", "orientation", s, f"{s}_arm_dir", f"the {s} arm is stretched out to the side", [A])
        def _(F_):
            v = _dot(arm_dir(F_, s), F_.side_dir(s))
            return v, [gt(v, 0.8, T_COS)]

        # --- leg orientations and positions ---
        @_reg(f"{s}_thigh_horizontal", "orientation", s, f"{s}_thigh_dir", f"the {s} thigh is horizontal", [L])
        def _(F_):
            v = thigh_dir(F_, s)[:, 2]
            return v, [gt(v, -0.35, T_COS), lt(v, 0.35, T_COS)]

        @_reg(f"{s}_thigh_vertical", "orientation", s, f"{s}_thigh_dir", f"the {s} thigh is vertical", [L])
        def _(F_):
            v = thigh_dir(F_, s)[:, 2]
            return v, [lt(v, -0.85, T_COS)]

        @_reg(f"{s}_shin_vertical", "orientation", s, f"{s}_shin_dir", f"the {s} shin is vertical", [L])
        def _(F_):
            v = shin_dir(F_, s)[:, 2]
            return v, [lt(v, -0.85, T_COS)]

        @_reg(f"{s}_shin_horizontal", "orientation", s, f"{s}_shin_dir", f"the {s} shin is horizontal", [L])
        def _(F_):
            v = shin_dir(F_, s)[:, 2]
            return v, [gt(v, -0.4, T_COS), lt(v, 0.4, T_COS)]

        @_reg(f"{s}_foot_raised", "position", s, f"{s}_foot_height", f"the {s} foot is raised off the ground", [L])
        def _(F_):
            v = foot_height(F_, s)
            return v, [gt(v, F_.m(0.15), F_.td())]

        @_reg(f"{s}_knee_raised", "position", s, f"{s}_knee_height", f"the {s} knee is raised to hip height", [L])
        def _(F_):
            v = F_.p(J["knee"])[:, 2] - F_.p(J["hip"])[:, 2]
            return v, [gt(v, -F_.m(0.12), F_.td())]

        @_reg(f"{s}_foot_forward", "position", s, f"{s}_foot_depth", f"the {s} foot is in front", [L])
        def _(F_):
            v = _dot(F_.p(J["ankle"]) - F_.p(PELVIS), F_.forward_h)
            return v, [gt(v, F_.m(0.25), F_.td())]

        @_reg(f"{s}_foot_back", "position", s, f"{s}_foot_depth", f"the {s} foot is behind", [L])
        def _(F_):
            v = _dot(F_.p(J["ankle"]) - F_.p(PELVIS), F_.forward_h)
            return v, [lt(v, -F_.m(0.20), F_.td())]

        # --- ground contact ---
        for part, idxs in (("foot", None), ("knee", J["knee"]), ("hand", J["wrist"])):

            def _mk_contact(part=part, idx=idxs):
                @_reg(f"{s}_{part}_on_ground", "contact", s, f"{s}_{part}_ground", f"the {s} {part} is on the ground",
                      [A if part == "hand" else L])
                def _(F_):
                    v = foot_height(F_, s) if idx is None else F_.z(idx)
                    return v, [lt(v, F_.m(0.14 if part == "knee" else 0.10), F_.td())]

            _mk_contact()

        if True:  # off-ground variants used by postures
            @_reg(f"{s}_knee_off_ground", "contact", s, f"{s}_knee_ground", f"the {s} knee is off the ground", [L])
            def _(F_):
                v = F_.z(J["knee"])
                return v, [gt(v, F_.m(0.25), F_.td())]

    _mk()


# --- two-sided distances ---
def _pair(name, kind, group, text, a, b, lo=None, hi=None):
    @_reg(name, kind, "both", group, text)
    def _(F_):
        v = _norm(F_.p(a) - F_.p(b))
        cl = []
        if lo is not None:
            cl.append(gt(v, F_.m(lo), F_.td()))
        if hi is not None:
            cl.append(lt(v, F_.m(hi), F_.td()))
        return v, cl


_pair("hands_together", "distance", "hands_dist", "the hands are together", L_WRIST, R_WRIST, hi=0.15)
_pair("hands_shoulder_width", "distance", "hands_dist", "the hands are shoulder-width apart", L_WRIST, R_WRIST, lo=0.28, hi=0.5)
_pair("hands_spread_wide", "distance", "hands_dist", "the hands are spread wide apart", L_WRIST, R_WRIST, lo=1.1)
_pair("feet_together", "distance", "feet_dist", "the feet are together", L_ANKLE, R_ANKLE, hi=0.14)
_pair("feet_shoulder_width", "distance", "feet_dist", "the feet are shoulder-width apart", L_ANKLE, R_ANKLE, lo=0.26, hi=0.48)
_pair("feet_wide_apart", "distance", "feet_dist", "the feet are wide apart", L_ANKLE, R_ANKLE, lo=0.6)
_pair("knees_together", "distance", "knees_dist", "the knees are together", L_KNEE, R_KNEE, hi=0.12)
_pair("knees_apart", "distance", "knees_dist", "the knees are apart", L_KNEE, R_KNEE, lo=0.42)


# --- torso ---
@_reg("torso_vertical", "orientation", None, "torso_dir", "the torso is upright", ["torso"])
def _(F_):
    v = F_.up[:, 2]
    return v, [gt(v, 0.88, T_COS)]


@_reg("torso_horizontal", "orientation", None, "torso_dir", "the torso is horizontal", ["torso"])
def _(F_):
    v = F_.up[:, 2]
    return v, [gt(v, -0.4, T_COS), lt(v, 0.4, T_COS)]


@_reg("torso_lean_forward", "orientation", None, "torso_lean", "the torso leans forward", ["torso"])
def _(F_):
    v = _dot(F_.up, F_.forward_h)
    return v, [gt(v, 0.5, T_COS)]


@_reg("torso_lean_back", "orientation", None, "torso_lean", "the torso leans back", ["torso"])
def _(F_):
    v = _dot(F_.up, F_.forward_h)
    return v, [lt(v, -0.3, T_COS)]


@_reg("facing_up", "orientation", None, "facing", "the chest faces up", ["torso"])
def _(F_):
    v = F_.forward[:, 2]
    return v, [gt(v, 0.7, T_COS)]


@_reg("facing_down", "orientation", None, "facing", "the chest faces down", ["torso"])
def _(F_):
    v = F_.forward[:, 2]
    return v, [lt(v, -0.7, T_COS)]


@_reg("pelvis_on_ground", "contact", None, "pelvis_ground", "the buttocks are on the ground", ["torso"])
def _(F_):
    v = F_.z(PELVIS)
    return v, [lt(v, F_.m(0.14), F_.td())]


@_reg("head_on_ground", "contact", None, "head_ground", "the head is on the ground", ["torso"])
def _(F_):
    v = F_.z(HEAD)
    return v, [lt(v, F_.m(0.15), F_.td())]


@_reg("pelvis_high", "position", None, "pelvis_height", "the hips are high", ["torso"])
def _(F_):
    v = F_.z(PELVIS)
    return v, [gt(v, F_.m(0.80), F_.td())]


@_reg("pelvis_low", "position", None, "pelvis_height", "the hips are low", ["torso"])
def _(F_):
    v = F_.z(PELVIS)
    return v, [lt(v, F_.m(0.55), F_.td())]


# ============================== whole-body postures ======================================
def _posture(id, text, group="posture", side=None, limbs=("torso", "left_leg", "right_leg")):
    def deco(fn):
        def f(F_):
            cl = fn(F_)
            return _truth_of(cl), cl

        POSECODES[id] = Posecode(id, "posture", side, group, text, f, tuple(limbs))
        return fn

    return deco


def _both(F_, fmt):
    return _all(F_, fmt.format("left"), fmt.format("right"))


@_posture("standing", "standing", limbs=("torso",))
def _(F_):
    return _all(F_, "torso_vertical", "pelvis_high")


@_posture("sitting", "sitting")
def _(F_):
    up = F_.up[:, 2]
    return [gt(up, 0.7, T_COS)] + _both(F_, "{}_thigh_horizontal") + _both(F_, "{}_hip_right_angle") + _both(F_, "{}_knee_bent")


@_posture("sitting_on_ground", "sitting on the ground")
def _(F_):
    up = F_.up[:, 2]
    return [gt(up, 0.6, T_COS)] + _all(F_, "pelvis_on_ground") + _both(F_, "{}_thigh_horizontal")


@_posture("kneeling", "kneeling")
def _(F_):
    up = F_.up[:, 2]
    return [gt(up, 0.75, T_COS)] + _both(F_, "{}_knee_on_ground") + _both(F_, "{}_shin_horizontal")


@_posture("squatting", "squatting")
def _(F_):
    up = F_.up[:, 2]
    cl = [gt(up, 0.3, T_COS)] + _all(F_, "pelvis_low")
    for s in SIDES:
        cl += [lt(knee_angle(F_, s), 75.0, T_ANG), lt(hip_angle(F_, s), 85.0, T_ANG)]
        cl += _all(F_, f"{s}_foot_on_ground", f"{s}_knee_off_ground")
    return cl


def _pelvis_down(F_):
    """The pelvis close to the floor (joints sit inside the body: lying on the side puts it ~0.2 m up)."""
    return [lt(F_.z(PELVIS), F_.m(0.32), F_.td())]


@_posture("lying_on_back", "lying on the back")
def _(F_):
    return _all(F_, "torso_horizontal", "facing_up") + _pelvis_down(F_)


@_posture("lying_on_front", "lying on the stomach")
def _(F_):
    return _all(F_, "torso_horizontal", "facing_down") + _pelvis_down(F_)


for _s in SIDES:

    def _mk_side(s=_s):
        o = OTHER[s]

        @_posture(f"lying_on_{s}_side", f"lying on the {s} side", side=s)
        def _(F_):
            v = F_.left[:, 2] * (1.0 if s == "right" else -1.0)  # the chosen side faces down
            return _all(F_, "torso_horizontal") + _pelvis_down(F_) + [gt(v, 0.7, T_COS)]

        @_posture(f"kneeling_on_{s}_knee", f"kneeling on the {s} knee", side=s)
        def _(F_):
            up = F_.up[:, 2]
            return [gt(up, 0.75, T_COS)] + _all(
                F_, f"{s}_knee_on_ground", f"{s}_shin_horizontal", f"{o}_foot_on_ground", f"{o}_knee_right_angle",
                f"{o}_knee_off_ground", f"{o}_thigh_horizontal",
            )

        @_posture(f"lunging_{s}", f"lunging forward on the {s} leg", side=s)
        def _(F_):
            up = F_.up[:, 2]
            return [gt(up, 0.75, T_COS), gt(knee_angle(F_, o), 130.0, T_ANG)] + _all(
                F_, f"{s}_knee_right_angle", f"{s}_foot_forward", f"{o}_foot_back", f"{s}_foot_on_ground", f"{o}_knee_off_ground",
            )

        @_posture(f"{s}_leg_raised", f"the {s} leg is raised", group=f"{s}_leg_raise", side=s, limbs=(f"{s}_leg",))
        def _(F_):
            v = foot_height(F_, s)
            return [gt(v, F_.m(0.30), F_.td())] + _all(F_, f"{o}_foot_on_ground")

        @_posture(f"standing_on_{s}_leg", f"standing on the {s} leg", side=s, limbs=("torso", f"{s}_leg"))
        def _(F_):
            v = foot_height(F_, o)
            return _all(F_, "torso_vertical", "pelvis_high", f"{s}_foot_on_ground", f"{s}_knee_straight") + [
                gt(v, F_.m(0.20), F_.td())
            ]

        @_posture(f"{s}_arm_raised", f"the {s} arm is raised above the head", group=f"{s}_arm_pose", side=s, limbs=(f"{s}_arm",))
        def _(F_):
            return _all(F_, f"{s}_hand_above_head", f"{s}_arm_up")

        @_posture(f"pointing_{s}", f"pointing forward with the {s} arm", group=f"{s}_arm_pose", side=s, limbs=(f"{s}_arm",))
        def _(F_):
            return _all(F_, f"{s}_arm_forward", f"{s}_elbow_straight", f"{s}_arm_horizontal")

        @_posture(f"{s}_hand_on_head", f"the {s} hand rests on the head", group=f"{s}_arm_pose", side=s, limbs=(f"{s}_arm",))
        def _(F_):
            v = _norm(F_.p(_J[s]["wrist"]) - (F_.p(HEAD) + F_.up * F_.m(0.10)[:, None]))
            return [lt(v, F_.m(0.16), F_.td())]

    _mk_side()


@_posture("all_fours", "on all fours")
def _(F_):
    return _all(F_, "torso_horizontal", "facing_down") + _both(F_, "{}_hand_on_ground") + _both(F_, "{}_knee_on_ground")


@_posture("bending_forward", "bending forward", group="posture_torso", limbs=("torso",))
def _(F_):
    cl = _all(F_, "torso_lean_forward") + [lt(F_.up[:, 2], 0.8, T_COS)]
    for s in SIDES:
        cl += [lt(hip_angle(F_, s), 135.0, T_ANG), gt(knee_angle(F_, s), 140.0, T_ANG)]
    return cl


@_posture("t_pose", "in a T-pose, arms straight out to the sides", group="arms_pose", limbs=("left_arm", "right_arm"))
def _(F_):
    return _both(F_, "{}_arm_sideways") + _both(F_, "{}_arm_horizontal") + _both(F_, "{}_elbow_straight")


@_posture("arms_spread", "arms spread wide", group="arms_pose", limbs=("left_arm", "right_arm"))
def _(F_):
    return _all(F_, "hands_spread_wide") + _both(F_, "{}_hand_to_side")


@_posture("arms_crossed", "arms crossed over the chest", group="arms_pose", limbs=("left_arm", "right_arm"))
def _(F_):
    cl = []
    for s in SIDES:
        o = OTHER[s]
        d = _norm(F_.p(_J[s]["wrist"]) - F_.p(_J[o]["elbow"]))
        cl += [lt(d, F_.m(0.16), F_.td())]
        cl += _all(F_, f"{s}_hand_across")
        w = F_.p(_J[s]["wrist"])
        cl += [lt(w[:, 2], F_.p(NECK)[:, 2], F_.td()), gt(w[:, 2], F_.p(SPINE1)[:, 2], F_.td()),
               gt(_dot(w - F_.p(SPINE3), F_.forward), F_.m(0.05), F_.td())]
    return cl


@_posture("hands_on_hips", "hands on the hips", group="arms_pose", limbs=("left_arm", "right_arm"))
def _(F_):
    return _both(F_, "{}_hand_on_hip") + _both(F_, "{}_elbow_bent")


@_posture("arms_raised", "both arms raised above the head", group="arms_pose", limbs=("left_arm", "right_arm"))
def _(F_):
    return _both(F_, "{}_hand_above_head") + _both(F_, "{}_arm_up")


@_posture("arms_down", "arms hanging down by the sides", group="arms_pose", limbs=("left_arm", "right_arm"))
def _(F_):
    return _both(F_, "{}_arm_down")


@_posture("hands_on_knees", "hands on the knees", group="arms_pose", limbs=("left_arm", "right_arm"))
def _(F_):
    return _both(F_, "{}_hand_on_knee")


@_posture("touching_toes", "touching the toes", group="arms_pose", limbs=("left_arm", "right_arm", "torso"))
def _(F_):
    return _both(F_, "{}_hand_near_foot")


IDS: tuple[str, ...] = tuple(POSECODES)
INDEX = {k: i for i, k in enumerate(IDS)}


# ============================== evaluation ===============================================
def features(joints: torch.Tensor) -> Features:
    return Features(joints)


def evaluate(joints: torch.Tensor | Features, ids=None) -> dict[str, PosecodeValue]:
    """Value, soft truth and loss of the given posecodes (all by default)."""
    F_ = joints if isinstance(joints, Features) else Features(joints)
    out = {}
    for i in ids or IDS:
        if i not in POSECODES:
            from interact.errors import InteractError

            raise InteractError(f"unknown posecode {i!r}: see interact.text.posecodes.IDS")
        cl = clauses(F_, i)
        out[i] = PosecodeValue(_value(F_, i), _truth_of(cl), _softplus_sum(cl))
    return out


def truth(joints: torch.Tensor | Features, ids=None) -> torch.Tensor:
    """(B, N) soft truths, columns in `ids` (default `IDS`) order."""
    ev = evaluate(joints, ids)
    return torch.stack([ev[i].truth for i in (ids or IDS)], -1)


def loss(joints: torch.Tensor | Features, id: str, negate: bool = False) -> torch.Tensor:
    """(B,) differentiable loss of one posecode; with `negate`, the loss of it NOT holding."""
    F_ = joints if isinstance(joints, Features) else Features(joints)
    cl = clauses(F_, id)
    if not negate:
        return _softplus_sum(cl)
    # not(all clauses) = -log(1 - prod sigmoid)
    log_t = -_softplus_sum(cl)                    # log sigmoid(c) = -softplus(-c)
    return -torch.log1p(-log_t.exp().clamp(max=1 - 1e-6))


def conflicts(a: str, b: str) -> bool:
    """True when two posecodes cannot both hold (same exclusive group)."""
    pa, pb = POSECODES[a], POSECODES[b]
    return a != b and pa.group is not None and pa.group == pb.group
