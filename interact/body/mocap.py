"""Motion capture in the CMU database's ASF/AMC form, read into joint positions and retargeted to
a body model's pose parameters.

ASF is the subject's skeleton (bone directions and lengths in the subject's rest frame, each bone's
local `axis` frame and degrees of freedom); AMC one frame per block, joint angles in degrees.
Forward kinematics follows the format: a bone's world rotation is
`R_parent @ C @ Rz(rz) @ Ry(ry) @ Rx(rx) @ C^-1` with `C` its axis frame, and its end lies
`length * R @ direction` beyond its parent's end. Units: `length 0.45` in `:units` means one file
unit is 1/0.45 inch; positions come out in metres, turned from the file's +Y up to +Z up.

Retargeting (`retarget`) fits the body's global orientation and body pose to the directions of
the limbs and trunk (hip to knee, knee to ankle, shoulder to elbow, ...), so it does not depend
on the subject's proportions; twist about a limb is set by the next bend (the knee's, the elbow's)
and by the foot.
"""

from __future__ import annotations

import gzip
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from interact.errors import InteractError

INCH = 0.0254
CMU_CREDIT = ("The data used in this project was obtained from mocap.cs.cmu.edu. The database was created with "
              "funding from NSF EIA-0196217.")
Y_UP_TO_Z_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])  # +90 degrees about X

# where each body joint sits on the CMU skeleton: the END of the named bone ("root": the hips' centre)
CMU_JOINTS = {
    "pelvis": "root", "left_hip": "lhipjoint", "right_hip": "rhipjoint", "left_knee": "lfemur",
    "right_knee": "rfemur", "left_ankle": "ltibia", "right_ankle": "rtibia", "left_foot": "lfoot",
    "right_foot": "rfoot", "spine1": "lowerback", "spine3": "upperback", "neck": "thorax", "head": "upperneck",
    "left_shoulder": "lclavicle", "right_shoulder": "rclavicle", "left_elbow": "lhumerus",
    "right_elbow": "rhumerus", "left_wrist": "lradius", "right_wrist": "rradius",
}
# segments whose directions the retargeting matches (from joint, to joint)
SEGMENTS = (
    ("pelvis", "spine3"), ("spine3", "neck"), ("neck", "head"), ("left_hip", "right_hip"),
    ("left_shoulder", "right_shoulder"),
    ("left_hip", "left_knee"), ("left_knee", "left_ankle"), ("left_ankle", "left_foot"),
    ("right_hip", "right_knee"), ("right_knee", "right_ankle"), ("right_ankle", "right_foot"),
    ("left_shoulder", "left_elbow"), ("left_elbow", "left_wrist"),
    ("right_shoulder", "right_elbow"), ("right_elbow", "right_wrist"),
)
# the body joints whose rotations those segments determine (the rest, feet, wrists, head and
# collars, stay near rest: no segment sees them, or the subjects' shoulders sit elsewhere)
OBSERVED = ("left_hip", "right_hip", "spine1", "left_knee", "right_knee", "spine2", "left_ankle", "right_ankle",
            "spine3", "neck", "left_shoulder", "right_shoulder", "left_elbow", "right_elbow")


@dataclass
class Bone:
    name: str
    direction: np.ndarray            # (3,) unit, rest frame
    length: float                    # file units
    axis: np.ndarray                 # (3,) degrees, the bone's local frame (XYZ)
    dofs: tuple = ()                 # e.g. ("rx", "ry", "rz")
    children: list = field(default_factory=list)


@dataclass
class Skeleton:
    bones: dict                      # name -> Bone; "root" included
    scale: float                     # metres per file unit
    root_order: tuple                # AMC root channels, e.g. ("tx", "ty", "tz", "rx", "ry", "rz")


def _open_text(path: Path) -> str:
    path = Path(path)
    if not path.is_file():
        raise InteractError(f"motion-capture file {path} not found")
    data = gzip.decompress(path.read_bytes()) if path.suffix == ".gz" else path.read_bytes()
    return data.decode("latin1").replace("\r", "")


def read_asf(path) -> Skeleton:
    """An ASF skeleton file (optionally gzipped)."""
    text = _open_text(path)
    length_unit = float((re.search(r"^\s*length\s+([\d.eE+-]+)", text, re.M) or [None, 1.0])[1])
    bones = {"root": Bone("root", np.zeros(3), 0.0, np.zeros(3))}
    order = re.search(r":root.*?order\s+([^\n]+)", text, re.S)
    root_order = tuple(t.lower() for t in order.group(1).split()) if order else ("tx", "ty", "tz", "rx", "ry", "rz")
    axis = re.search(r":root.*?axis\s+([^\n]+)", text, re.S)
    if axis and axis.group(1).split()[0].upper() != "XYZ":
        raise InteractError(f"{path}: root axis order {axis.group(1).strip()} is not supported (XYZ only)")
    data = text.split(":bonedata", 1)[-1].split(":hierarchy", 1)
    if len(data) != 2:
        raise InteractError(f"{path} is not an ASF skeleton: no :bonedata and :hierarchy sections")
    for block in re.findall(r"begin(.*?)end", data[0], re.S):
        fields = {}
        for line in block.strip().splitlines():
            bits = line.split()
            if bits:
                fields.setdefault(bits[0], bits[1:])
        try:
            name = fields["name"][0]
            direction = np.array([float(x) for x in fields["direction"][:3]])
            axis_v = np.array([float(x) for x in fields["axis"][:3]])
            order = fields["axis"][3].upper() if len(fields["axis"]) > 3 else "XYZ"
            length = float(fields["length"][0])
        except (KeyError, IndexError, ValueError):
            raise InteractError(f"{path}: a bone block lacks name, direction, length or axis") from None
        if order != "XYZ":
            raise InteractError(f"{path}: bone {name} has axis order {order}; only XYZ is supported")
        norm = np.linalg.norm(direction)
        bones[name] = Bone(name, direction / norm if norm > 0 else direction, length, axis_v,
                           tuple(d.lower() for d in fields.get("dof", [])))
    for line in re.search(r"begin(.*?)end", data[1], re.S).group(1).strip().splitlines():
        parent, *children = line.split()
        for c in children:
            if parent not in bones or c not in bones:
                raise InteractError(f"{path}: hierarchy names an unknown bone ({parent} -> {c})")
            bones[parent].children.append(c)
    return Skeleton(bones, INCH / length_unit, root_order)


def read_amc(path, skeleton: Skeleton) -> dict[str, np.ndarray]:
    """AMC frames: bone name -> (T, channels) values (root: as `skeleton.root_order`), degrees."""
    text = _open_text(path)
    frames, current = [], None
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith(("#", ":")):
            continue
        if line.isdigit():
            current = {}
            frames.append(current)
            continue
        if current is None:
            raise InteractError(f"{path}: values before the first frame number; not an AMC file")
        name, *values = line.split()
        current[name] = [float(v) for v in values]
    if not frames:
        raise InteractError(f"{path} holds no frames")
    names = set(frames[0])
    return {n: np.array([f[n] for f in frames if n in f], dtype=np.float64) for n in names}


def _rot(axis: str, deg: np.ndarray) -> np.ndarray:
    """(T,) degrees -> (T, 3, 3) rotations about x, y or z."""
    a = np.radians(deg)
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    m = {"x": [[o, z, z], [z, c, -s], [z, s, c]], "y": [[c, z, s], [z, o, z], [-s, z, c]],
         "z": [[c, -s, z], [s, c, z], [z, z, o]]}[axis]
    return np.moveaxis(np.array(m), (0, 1), (-2, -1))


def _euler_xyz(deg: np.ndarray) -> np.ndarray:
    """(T, 3) degrees about x, y, z -> (T, 3, 3) = Rz @ Ry @ Rx (the ASF 'XYZ' order)."""
    return _rot("z", deg[:, 2]) @ _rot("y", deg[:, 1]) @ _rot("x", deg[:, 0])


def joint_positions(skeleton: Skeleton, motion: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Forward kinematics: bone name -> (T, 3) world position of its END, metres, +Z up
    ("root": the root's position)."""
    T = len(motion["root"])
    root = motion["root"]
    channels = {c: root[:, i] for i, c in enumerate(skeleton.root_order)}
    rot = _euler_xyz(np.stack([channels.get(f"r{a}", np.zeros(T)) for a in "xyz"], 1))
    pos = np.stack([channels.get(f"t{a}", np.zeros(T)) for a in "xyz"], 1)
    world = {"root": (rot, pos)}
    out = {"root": pos}
    stack = [("root", c) for c in skeleton.bones["root"].children]
    while stack:
        parent, name = stack.pop()
        bone = skeleton.bones[name]
        C = _euler_xyz(bone.axis[None])[0]
        angles = np.zeros((T, 3))
        values = motion.get(name)
        for i, dof in enumerate(bone.dofs):
            if values is not None and i < values.shape[1]:
                angles[:, "xyz".index(dof[1])] = values[:, i]
        R = world[parent][0] @ C @ _euler_xyz(angles) @ C.T
        p = world[parent][1] + bone.length * (R @ bone.direction)
        world[name] = (R, p)
        out[name] = p
        stack.extend((name, c) for c in bone.children)
    return {k: (v * skeleton.scale) @ Y_UP_TO_Z_UP.T for k, v in out.items()}


def body_joints(positions: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Body joint name -> (T, 3) positions from a CMU skeleton's bone ends (`CMU_JOINTS`)."""
    missing = sorted({b for b in CMU_JOINTS.values() if b not in positions})
    if missing:
        raise InteractError(f"the skeleton lacks CMU bones {', '.join(missing)}; only CMU-style ASF files retarget")
    return {j: positions[b] for j, b in CMU_JOINTS.items()}


def retarget(body, joints: dict[str, np.ndarray], iters: int = 300, lr: float = 0.05, batch: int = 4096,
             rest: float = 1e-2) -> dict[str, np.ndarray]:
    """Fit `body`'s (a BodyModel's) `global_orient` and `body_pose` to target joint positions
    (`body_joints`), frame by frame, by matching segment directions (`SEGMENTS`), within the
    anatomical limits. What the directions leave open (twist about a straight limb, the joints no
    segment sees) is pulled toward the rest pose (`rest` weight), so it comes out the same way
    in every frame. Returns smplx-style arrays (T, 3) and (T, 63), plus `transl` (T, 3) that puts
    the body's pelvis on the target's."""
    import torch

    from interact.body.lbs import KinematicChain
    from interact.body.prior import joint_limits, limit_penalty
    from interact.body.rotations import axis_angle_to_matrix

    names = list(body.joint_names)
    index = {n: names.index(n) for n in CMU_JOINTS}
    a = torch.tensor([index[s] for s, _ in SEGMENTS])
    b = torch.tensor([index[e] for _, e in SEGMENTS])
    target = torch.as_tensor(np.stack([joints[e] - joints[s] for s, e in SEGMENTS], 1), dtype=torch.float32)
    target = target / target.norm(dim=-1, keepdim=True).clamp_min(1e-6)
    n_body = 22                                       # pelvis and the 21 body joints: hands play no part
    chain = KinematicChain(np.asarray(body.parents)[:n_body])
    J_rest = body.shaped().J_rest[:, :n_body]
    limits = joint_limits()
    T = target.shape[0]

    def pose_joints(orient, pose):
        rot = axis_angle_to_matrix(torch.cat([orient, pose], 1).reshape(len(orient), n_body, 3))
        return chain(rot, J_rest.expand(len(orient), -1, -1))[0]

    orient_out, pose_out = [], []
    for start in range(0, T, batch):
        tgt = target[start:start + batch]
        n = len(tgt)
        orient = _initial_orient(joints, start, n).requires_grad_(True)
        pose = torch.zeros(n, 63, requires_grad=True)
        opt = torch.optim.Adam([orient, pose], lr=lr)
        for _ in range(iters):
            opt.zero_grad()
            posed = pose_joints(orient, pose)
            seg = posed[:, b] - posed[:, a]
            seg = seg / seg.norm(dim=-1, keepdim=True).clamp_min(1e-6)
            loss = ((seg - tgt) ** 2).sum((1, 2)) + 10.0 * limit_penalty(pose, limits) + rest * (pose ** 2).sum(1)
            loss.sum().backward()
            opt.step()
        orient_out.append(orient.detach())
        pose_out.append(pose.detach())
    orient, pose = torch.cat(orient_out), torch.cat(pose_out)
    with torch.no_grad():
        pelvis = pose_joints(orient, pose)[:, 0]
    transl = torch.as_tensor(joints["pelvis"], dtype=torch.float32) - pelvis
    return {"global_orient": orient.numpy(), "body_pose": pose.numpy(), "transl": transl.numpy()}


def _initial_orient(joints: dict, start: int, n: int):
    """Root orientation from the hips' line and the trunk's, as axis-angle (n, 3): the start of
    the fit (the model's rest faces +Z with +Y up; the target is +Z up)."""
    import torch

    from interact.body.rotations import matrix_to_axis_angle

    sl = slice(start, start + n)
    left = joints["left_hip"][sl] - joints["right_hip"][sl]             # body +X
    up = joints["spine3"][sl] - joints["pelvis"][sl]                     # body +Y
    x = left / np.linalg.norm(left, axis=1, keepdims=True)
    y = up - (up * x).sum(1, keepdims=True) * x
    y = y / np.linalg.norm(y, axis=1, keepdims=True)
    z = np.cross(x, y)
    R = np.stack([x, y, z], -1)                                          # columns: body axes in the world
    return matrix_to_axis_angle(torch.as_tensor(R, dtype=torch.float32)).clone()
