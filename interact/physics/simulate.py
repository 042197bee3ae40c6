"""Would the body stay where it was put? Hold the pose with joint-space PD control under gravity
for a couple of seconds in MuJoCo and measure what happened.

    sim = simulate(body_model, params, scene, relations=[{"body_part": "buttocks", "object_part": "bench.seat"}])
    sim.report["stable"], sim.report["root_displacement_m"]; sim.frames (smplx-style (T, D) arrays)

Verdicts (defaults in `Settings`): the body **moved** when its pelvis ends more than 5 cm from where it
started; it **fell** when the pelvis dropped more than 15 cm, the head more than 30 cm, or the
trunk (pelvis to neck) turned more than 45 degrees; it is **stable** when it neither moved nor fell.
Forces and torques are averaged over the last `window` seconds, when a body that holds has settled.
"""

from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass, field

import numpy as np

from interact import io, measure
from interact.errors import InteractError
from interact.physics.body_model import DENSITY, PhysicsBody, build_body
from interact.physics.mjcf import ModelSettings, model_xml
from interact.physics.scene_model import scene_geoms

GRAVITY = 9.81
PELVIS, NECK, HEAD = 0, 12, 15
PENETRATION_VERTICES = 3000   # surface vertices whose penetration is tracked between the first and last frames


@dataclass
class Settings:
    duration: float = 2.0       # s simulated
    fps: int = 25               # recorded frames per second
    window: float = 0.5         # s at the end over which forces and torques are averaged
    moved: float = 0.05         # m: root displacement that counts as moving
    pelvis_drop: float = 0.15   # m: a pelvis drop that counts as falling
    head_drop: float = 0.30     # m
    tilt: float = 45.0          # degrees the trunk may turn before it counts as falling
    margin: float = 1.0         # m around the body within which scene solids are modelled
    density: float = DENSITY
    model: ModelSettings = field(default_factory=ModelSettings)


@dataclass
class Simulation:
    report: dict                # what simulation.json holds
    frames: dict                # smplx-style parameters per recorded frame, name -> (T, D)
    times: np.ndarray           # (T,) seconds
    vertices: np.ndarray        # (T, V, 3) world vertices per frame
    joints: np.ndarray          # (T, J, 3)

    @property
    def stable(self) -> bool:
        return bool(self.report["stable"])

    def save_npz(self, path, body) -> None:
        """The frames as a result.npz (`interact view` reads it): the final state as the body
        (`global_orient` ... (1, D), `vertices`, `joints`), every frame as a candidate
        (`candidates_<name>` (T, D)), plus `times` and `fps`. Written atomically."""
        arrays = {k: v[-1:] for k, v in self.frames.items()}
        arrays.update({f"candidates_{k}": v for k, v in self.frames.items()})
        arrays.update(vertices=self.vertices[-1].astype(np.float32), joints=self.joints[-1].astype(np.float32),
                      faces=np.asarray(body.faces, np.int64), times=self.times.astype(np.float32),
                      fps=np.float32(self.report["settings"]["fps"]))
        io.save_npz(path, **arrays)

    def save_report(self, path) -> None:
        """simulation.json: the report, written atomically."""
        io.write_bytes(path, json.dumps(self.report, indent=2).encode())


def simulate(model, params: dict, scene, relations=(), settings: Settings | None = None, progress=None) -> Simulation:
    """Simulate one body (`model` a BodyModel, `params` smplx-style (1, D) arrays, world frame) in
    `scene` (a Scene). `relations`: the prompt's contacts (dicts with body_part, object_part, kind)
    whose forces are reported. `progress(message)` hears about slow one-off steps."""
    import mujoco
    import torch

    s = settings or Settings()
    model = model.to("cpu")   # MuJoCo simulates on the CPU, whichever device the body was optimised on
    timings = {}
    t0 = time.perf_counter()
    params = {k: np.asarray(v, np.float32).reshape(1, -1) for k, v in params.items()}
    for k, v in params.items():
        if not np.all(np.isfinite(v)):
            raise InteractError(f"body parameter {k} holds NaN or infinite values; simulate a finite pose")
    pb = build_body(model, params, s.density)
    timings["body"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    with torch.no_grad():
        start = model(**{k: torch.as_tensor(v) for k, v in params.items()}).vertices[0].numpy()
    region = np.stack([start.min(0) - s.margin, start.max(0) + s.margin])
    geoms = scene_geoms(scene, region, progress)
    timings["scene"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    try:
        m = mujoco.MjModel.from_xml_string(model_xml(pb, geoms, s.model))
    except ValueError as exc:
        raise InteractError(f"MuJoCo could not build the model of {model.name} in scene {scene.name} ({exc}); "
                            "check the scene's meshes are not degenerate") from None
    d = mujoco.MjData(m)
    timings["compile"] = time.perf_counter() - t0
    run = _run(m, d, pb, geoms, s)
    timings["simulate"] = run.pop("seconds")

    t0 = time.perf_counter()
    frames = _frames(model, params, run["qpos"], run["qadr"])
    with torch.no_grad():
        out = model(**{k: torch.as_tensor(v) for k, v in frames.items()})
    vertices, joints = out.vertices.numpy(), out.joints.numpy()
    depth = _depths(scene, vertices, model.even_subset(PENETRATION_VERTICES))
    timings["measure"] = time.perf_counter() - t0

    report = _report(pb, model, geoms, run, joints, depth, relations, s, m)
    margin = support_margin(run["com0"], vertices[0], scene.sdf(vertices[0]))
    report["support_margin_m"] = None if margin is None else round(margin, 4)
    report["warnings"] = _warnings(scene, pb)
    report["timings"] = {k: round(v, 3) for k, v in timings.items()}
    return Simulation(report=report, frames=frames, times=run["times"], vertices=vertices, joints=joints)


def support_margin(com: np.ndarray, vertices: np.ndarray, sdf: np.ndarray, touch: float = 0.01) -> float | None:
    """How far (m) the centre of mass lies inside (+) or outside (-) the support polygon: the
    horizontal convex hull of the vertices within `touch` of the scene and below the centre of
    mass. None with fewer than three such vertices."""
    from scipy.spatial import ConvexHull, QhullError

    pts = vertices[(sdf < touch) & (vertices[:, 2] < com[2])][:, :2]
    if len(pts) < 3:
        return None
    try:
        hull = ConvexHull(pts)
    except QhullError:       # collinear: a knife-edge support
        return None
    inside = -(hull.equations[:, :2] @ com[:2] + hull.equations[:, 2]).max()
    if inside >= 0:
        return float(inside)
    poly = pts[hull.vertices]     # outside: the distance to the nearest edge
    a, b = poly, np.roll(poly, -1, 0)
    t = np.clip(((com[:2] - a) * (b - a)).sum(1) / np.maximum(((b - a) ** 2).sum(1), 1e-12), 0, 1)
    return -float(np.linalg.norm(a + t[:, None] * (b - a) - com[:2], axis=1).min())


def _depths(scene, vertices: np.ndarray, subset: np.ndarray) -> np.ndarray:
    """(T,) deepest penetration per frame: every vertex in the first and last frames, an even
    subset of the surface in between."""
    depth = measure.deepest_penetration(scene.sdf(vertices[:, subset]))
    depth[[0, -1]] = measure.deepest_penetration(scene.sdf(vertices[[0, -1]]))
    return depth


def _addresses(m, pb: PhysicsBody):
    """qpos and actuator indices (S-1, 3) of each segment's three hinges."""
    jid = np.array([[m.joint(f"{seg.name}_{a}").id for a in "xyz"] for seg in pb.segments[1:]])
    aid = np.array([[m.actuator(f"{seg.name}_{a}").id for a in "xyz"] for seg in pb.segments[1:]])
    return m.jnt_qposadr[jid], aid


def _run(m, d, pb: PhysicsBody, geoms, s: Settings) -> dict:
    """Step the model; record qpos per frame, contact forces and actuator torques in the window."""
    import mujoco

    qadr, aid = _addresses(m, pb)
    d.qpos[qadr] = pb.q0
    d.ctrl[aid] = pb.q0
    mujoco.mj_forward(m, d)
    com0 = (m.body_mass[:, None] * d.xipos).sum(0) / m.body_mass.sum()
    dt = m.opt.timestep
    per_frame = max(1, int(round(1.0 / (s.fps * dt))))
    n_frames = int(round(s.duration / (per_frame * dt)))
    window_start = (n_frames * per_frame) - int(round(s.window / dt))
    body_geom = np.zeros(m.ngeom, bool)
    scene_index = np.full(m.ngeom, -1)
    geom_segment = np.full(m.ngeom, -1)
    for i in range(len(pb.segments)):
        g = m.geom(f"body{i}").id
        body_geom[g], geom_segment[g] = True, i
    for k in range(len(geoms)):
        scene_index[m.geom(f"scene{k}").id] = k
    pair_force = {}          # (segment, scene geom) -> summed world force on the body (3,)
    torque_sum = np.zeros(m.nu)
    torque_peak = np.zeros(m.nu)
    qpos = [d.qpos.copy()]
    peak_contact = 0.0
    f6 = np.zeros(6)
    t0 = time.perf_counter()
    step = 0
    for _ in range(n_frames):
        for _ in range(per_frame):
            mujoco.mj_step(m, d)
            step += 1
            torque_peak = np.maximum(torque_peak, np.abs(d.actuator_force))
            if d.ncon:
                peak_contact = max(peak_contact, float(-d.contact.dist[:d.ncon].min()))
            if step > window_start:
                torque_sum += np.abs(d.actuator_force)
                for c in range(d.ncon):
                    g1, g2 = d.contact.geom[c]
                    if body_geom[g1] == body_geom[g2]:
                        continue
                    mujoco.mj_contactForce(m, d, c, f6)
                    f = d.contact.frame[c].reshape(3, 3).T @ f6[:3]    # world force of geom1 on geom2
                    seg, sg = (geom_segment[g2], scene_index[g1]) if body_geom[g2] else (geom_segment[g1], scene_index[g2])
                    f = f if body_geom[g2] else -f
                    pair_force[(seg, sg)] = pair_force.get((seg, sg), 0.0) + f
        qpos.append(d.qpos.copy())
    n_window = step - window_start
    return dict(qpos=np.asarray(qpos), times=np.arange(n_frames + 1) * per_frame * dt,
                pair_force={k: v / n_window for k, v in pair_force.items()},
                torque_mean=torque_sum / n_window, torque_peak=torque_peak, aid=aid, qadr=qadr,
                peak_contact=max(peak_contact, 0.0), com0=com0, seconds=time.perf_counter() - t0)


def _frames(model, params: dict, qpos: np.ndarray, qadr: np.ndarray) -> dict:
    """smplx-style parameters (T, D) of recorded states: root from the free joint, body joints from
    the hinges; everything else (shape, fingers, face) as given."""
    import torch
    from scipy.spatial.transform import Rotation

    T = len(qpos)
    angles = qpos[:, qadr]                                                  # (T, 21, 3)
    body = Rotation.from_euler("XYZ", angles.reshape(-1, 3)).as_rotvec().reshape(T, -1)
    w, x, y, z = qpos[:, 3:7].T
    root = Rotation.from_quat(np.stack([x, y, z, w], 1))
    betas = torch.as_tensor(params["betas"]) if "betas" in params else None
    j0 = model.shaped(betas).J_rest[0, 0].double().numpy()       # smplx rotates the root about it
    out = {k: np.repeat(v, T, 0) for k, v in params.items()}
    out["global_orient"] = root.as_rotvec().astype(np.float32)
    out["transl"] = (qpos[:, :3] - j0).astype(np.float32)
    bp = out["body_pose"].copy()
    bp[:, :body.shape[1]] = body
    out["body_pose"] = bp.astype(np.float32)
    return out


def _report(pb: PhysicsBody, model, geoms, run, joints, depth, relations, s: Settings, m) -> dict:
    mass = pb.mass
    weight = mass * GRAVITY
    p0, p1 = joints[0, PELVIS], joints[-1, PELVIS]
    trunk0, trunk1 = joints[0, NECK] - joints[0, PELVIS], joints[-1, NECK] - joints[-1, PELVIS]
    tilt = _angle(trunk0, trunk1)
    rot = _rotation_angle(run["qpos"][0, 3:7], run["qpos"][-1, 3:7])
    displacement = float(np.linalg.norm(p1 - p0))
    pelvis_drop = float(p0[2] - joints[:, PELVIS, 2].min())
    head_drop = float(joints[0, HEAD, 2] - joints[:, HEAD, 2].min())
    fell = pelvis_drop > s.pelvis_drop or head_drop > s.head_drop or tilt > s.tilt
    moved = displacement >= s.moved

    loads = {}
    for (seg, sg), f in run["pair_force"].items():
        loads[geoms[sg].part] = loads.get(geoms[sg].part, 0.0) + f[2]
    contacts = []
    for r in relations:
        ids = model.parts.get(r["body_part"])
        segs = pb.segments_of(ids) if ids is not None and len(ids) else []
        f = sum((v for (seg, sg), v in run["pair_force"].items()
                 if seg in segs and geoms[sg].part == r["object_part"]), np.zeros(3))
        contacts.append(dict(body_part=r["body_part"], object_part=r["object_part"], kind=r.get("kind", "on"),
                             segments=[pb.segments[i].name for i in segs], force_n=round(float(np.linalg.norm(f)), 2),
                             vertical_n=round(float(f[2]), 2), weight_share=round(float(f[2] / weight), 4)))
    requested = {r["object_part"] for r in relations}
    support = sum(v for k, v in loads.items() if k in requested) / weight if requested else None

    torques = {}
    for i, seg in enumerate(pb.segments[1:]):
        a = run["aid"][i]
        mean, peak = run["torque_mean"][a], run["torque_peak"][a]
        torques[seg.name] = dict(mean_nm=round(float(np.linalg.norm(mean)), 2), peak_nm=round(float(peak.max()), 2),
                                 limit_nm=round(seg.torque, 1), load=round(float(mean.max() / seg.torque), 3))
    strained = sorted(n for n, t in torques.items() if t["load"] >= 0.9)
    ke = float(depth.argmax())
    return dict(
        stable=bool(not fell and not moved), fell=bool(fell), moved=bool(moved),
        root_displacement_m=round(displacement, 4),
        root_horizontal_m=round(float(np.linalg.norm((p1 - p0)[:2])), 4),
        root_rotation_deg=round(rot, 2), pelvis_drop_m=round(pelvis_drop, 4), head_drop_m=round(head_drop, 4),
        trunk_tilt_deg=round(tilt, 2),
        mass_kg=round(mass, 2), weight_n=round(weight, 1),
        contacts=contacts,
        support_share=None if support is None else round(float(support), 4),
        loads={k: round(float(v / weight), 4) for k, v in sorted(loads.items(), key=lambda kv: -kv[1])},
        penetration=dict(start_m=round(float(depth[0]), 4), end_m=round(float(depth[-1]), 4),
                         peak_m=round(float(depth.max()), 4), peak_time_s=round(float(run["times"][int(ke)]), 3),
                         simulator_peak_m=round(run["peak_contact"], 4)),
        peak_penetration_m=round(float(depth.max()), 4),
        torques=torques, strained_joints=strained,
        model=dict(segments=len(pb.segments), dofs=int(m.nv), scene_geoms=len(geoms),
                   hull_vertices=int(sum(len(sg.hull) for sg in pb.segments)), density_kg_m3=s.density,
                   mesh_volume_m3=round(pb.mesh_volume, 5), widened_limits=pb.widened, beyond_limits=pb.beyond),
        settings=asdict(s),
    )


def _warnings(scene, pb: PhysicsBody) -> list[str]:
    out = []
    if scene.prox_grid is not None:
        out.append(f"scene {scene.name} is a PROX SDF without meshes: only its floor and mesh objects collide")
    if pb.beyond:
        out.append("the pose is beyond the optimiser's joint limits at " + ", ".join(pb.beyond)
                   + "; the simulator's limits were widened to admit it")
    return out


def _angle(a, b) -> float:
    c = np.dot(a, b) / max(np.linalg.norm(a) * np.linalg.norm(b), 1e-12)
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))


def _rotation_angle(q0, q1) -> float:
    """Degrees between two unit quaternions (w x y z)."""
    dot = abs(float(np.dot(q0, q1)) / max(np.linalg.norm(q0) * np.linalg.norm(q1), 1e-12))
    return float(np.degrees(2 * np.arccos(np.clip(dot, -1.0, 1.0))))
