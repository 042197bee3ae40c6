"""`animate(text, scene)` -> `Motion`: steps, key states, the initial motion, the trajectory
optimisation, then every check measured on the frames themselves."""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch

from interact import __version__
from interact.errors import InteractError
from interact.measure import deepest_penetration
from interact.motion import metrics
from interact.motion.keystates import J
from interact.motion.steps import split_steps
from interact.motion.timeline import Planner, slerp_rotvecs
from interact.motion.trajectory import TrajectoryConfig, optimise_trajectory
from interact.tolerances import PENETRATION_MAX

MOTION_FILES = ("motion.npz", "motion.bvh", "motion.glb", "report.json")
MAX_SKATING = 2.0           # cm/s: mean planted-foot speed


@dataclass
class Motion:
    prompt: str
    scene: object
    body: object
    fps: int
    params: dict             # per-frame smplx-style parameters (T, D)
    joints: np.ndarray       # (T, J, 3)
    steps: list
    segments: list
    planted: np.ndarray      # (T, 2)
    metrics: dict
    step_reports: list
    terms: dict
    timings: dict
    warnings: list = field(default_factory=list)

    @property
    def num_frames(self) -> int:
        return len(self.params["transl"])

    def vertices(self, frames=None) -> np.ndarray:
        idx = np.arange(self.num_frames) if frames is None else np.asarray(frames)
        batch = {k: torch.as_tensor(v[idx]) for k, v in self.params.items()}
        with torch.no_grad():
            return self.body(**batch).vertices.numpy()

    def report(self) -> dict:
        return {
            "interact_version": __version__,
            "prompt": self.prompt,
            "scene": {"name": self.scene.name, "id": self.scene.id},
            "body": {"name": self.body.name, "kind": self.body.kind},
            "fps": self.fps, "frames": self.num_frames, "seconds": round(self.num_frames / self.fps, 3),
            "steps": self.step_reports,
            "metrics": self.metrics,
            "trajectory_terms": self.terms,
            "timings": {k: round(v, 3) for k, v in self.timings.items()},
            "warnings": self.warnings,
        }

    def summary(self) -> str:
        m = self.metrics
        lines = [f"prompt     {self.prompt}", f"scene      {self.scene.name}   {self.num_frames} frames at {self.fps} fps"]
        for s in self.step_reports:
            mark = "ok " if s["holds"] else "MISS"
            lines.append(f"  [{mark}] {s['text']}  ({s['verb']}, frames {s['frames'][0]}-{s['frames'][1]})"
                         + (f"  {s['detail']}" if s.get("detail") else ""))
        lines.append(f"metrics    steps holding {m['steps_holding']:.2f}   planted skating {m['planted_skating_cm_s']:.2f} cm/s   "
                     f"skating (<5 cm) {m['foot_skating_cm_s']:.2f} cm/s   max penetration {100 * m['penetration_max_m']:.1f} cm   "
                     f"jerk {m['jerk_m_s3']:.0f} m/s^3")
        for w in self.warnings:
            lines.append(f"warning    {w}")
        lines.append("time       " + "  ".join(f"{k} {v:.1f}s" for k, v in self.timings.items()))
        return "\n".join(lines)

    def write(self, folder: Path) -> None:
        """motion.npz, motion.bvh, motion.glb and report.json into an existing folder."""
        from interact.motion.amass import write_npz
        from interact.motion.export_bvh import write_bvh
        from interact.motion.export_gltf import write_glb

        t0 = time.perf_counter()
        folder = Path(folder)
        write_npz(folder / "motion.npz", self.body, self.params, self.fps, self.joints, planted=self.planted)
        write_bvh(folder / "motion.bvh", self.body, self.params, self.fps)
        write_glb(folder / "motion.glb", self.body, self.params, self.fps)
        self.timings["files"] = time.perf_counter() - t0
        self.write_report(folder)

    def write_report(self, folder: Path) -> None:
        (Path(folder) / "report.json").write_text(json.dumps(self.report(), indent=2, default=_jsonable))

    def save(self, out, overwrite: bool = False) -> Path:
        from interact.io import atomic_folder

        with atomic_folder(out, overwrite) as tmp:
            self.write(tmp)
        return Path(out)


def _jsonable(x):
    if isinstance(x, (np.floating, np.integer, np.bool_)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    return str(x)


def animate(text: str, scene, body=None, seconds: float | None = None, fps: int = 30, seed: int = 0,
            config=None, iters: int | None = None, progress: bool = False) -> Motion:
    """A motion of the body doing what `text` says in `scene` (a `Scene` or a name/path)."""
    from interact.body import BodyModel
    from interact.scene import Scene

    timings = {}
    t_start = time.perf_counter()
    if fps < 1 or fps > 240:
        raise InteractError(f"fps must be between 1 and 240, got {fps}", arg="fps")
    if seconds is not None and not (0.5 <= seconds <= 120):
        raise InteractError(f"seconds must be between 0.5 and 120, got {seconds}", arg="seconds")
    scene = scene if isinstance(scene, Scene) else Scene.load(scene)
    body = BodyModel.load(body)
    steps = split_steps(text, scene)
    t0 = time.perf_counter()
    planner = Planner(scene, body, fps, config, seed)
    timings["floor_map"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    tl = planner.build(steps)
    timings["key_states"] = sum(s.seconds for s in planner.opt.cache.values())
    timings["plan"] = time.perf_counter() - t0 - timings["key_states"]
    arrays = tl.arrays()
    segments = tl.segments
    pairs, reach = tl.pairs, tl.reach
    if seconds is not None:
        n = max(2, int(round(seconds * fps)))
        scale = (n - 1) / max(len(arrays["transl"]) - 1, 1)
        reach = [(int(round(f * scale)), a, z) for f, a, z in reach]
        arrays, segments, pairs = retime(arrays, segments, pairs, n)
    cfg = TrajectoryConfig()
    if iters is not None:
        cfg.iters = max(0, int(iters))
    t0 = time.perf_counter()
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=cfg.iters, desc="trajectory", leave=False)
    params, terms = optimise_trajectory(body, scene, arrays, pairs, cfg, progress=(lambda i: bar.update(1)) if bar else None,
                                        reach=reach)
    if bar:
        bar.close()
    timings["trajectory"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    motion = Motion(prompt=text, scene=scene, body=body, fps=fps, params=params, joints=np.zeros(0), steps=steps,
                    segments=segments, planted=arrays["planted"], metrics={}, step_reports=[], terms=terms,
                    timings=timings)
    measure(motion, planner)
    timings["measure"] = time.perf_counter() - t0
    timings["total"] = time.perf_counter() - t_start
    return motion


def measure(motion: Motion, planner) -> None:
    """Metrics over all frames and each step's checks on its own frames."""
    verts = motion.vertices()
    with torch.no_grad():
        motion.joints = motion.body(**{k: torch.as_tensor(v) for k, v in motion.params.items()}).joints.numpy()
    grid = motion.scene.sdf_grid()
    with torch.no_grad():
        sdf = grid(torch.as_tensor(verts)).numpy()
    m = {}
    m.update(metrics.foot_skating(verts, motion.body, planner.fm, motion.fps, motion.planted))
    deepest = deepest_penetration(sdf)                  # (T,) each frame's deepest penetration
    pen = metrics.penetration(sdf, deepest)
    m.update({k: v for k, v in pen.items()})
    m["jerk_m_s3"] = metrics.jerk(motion.joints, motion.fps)
    reports = []
    for seg in motion.segments:
        if seg.step < 0 or seg.verb == "end":
            continue
        rep = step_report(motion, planner, seg)
        sl = slice(seg.start, seg.end)
        rep["metrics"] = metrics.foot_skating(verts[sl], motion.body, planner.fm, motion.fps, motion.planted[sl])
        rep["metrics"]["penetration_max_m"] = round(float(deepest[sl].max()), 4)
        reports.append(rep)
    by_step = {}
    for r in reports:
        by_step.setdefault(r["step"], []).append(r["holds"])
    m["steps_holding"] = round(float(np.mean([all(v) for v in by_step.values()])), 3) if by_step else 1.0
    m["max_penetration_ok"] = bool(m["penetration_max_m"] <= PENETRATION_MAX)
    m["skating_ok"] = bool(m["planted_skating_cm_s"] <= MAX_SKATING)
    motion.metrics = m
    motion.step_reports = reports


def step_report(motion: Motion, planner, seg) -> dict:
    rep = {"step": seg.step, "text": seg.label, "verb": seg.verb, "kind": seg.kind, "frames": [seg.start, seg.end - 1],
           "seconds": round((seg.end - seg.start) / motion.fps, 3)}
    checks = []
    if seg.kind == "state":
        frame, _, state = seg.keys[-1]
        params = {k: v[frame] for k, v in motion.params.items()}
        verified = planner.opt.verify(seg.info["prompt"], params)
        rep["key_state"] = {"prompt": seg.info["prompt"], "frame": frame, "optimiser": state.checks,
                            "on_frame": verified, "optimise_seconds": round(state.seconds, 3)}
        checks.append({"text": f"key state '{seg.info['prompt']}' checks on frame {frame}",
                       "holds": verified["passed"] == verified["total"],
                       "value": f"{verified['passed']}/{verified['total']}"})
        if "lying" in seg.info["prompt"]:
            checks.append({"text": "trunk horizontal", "holds": metrics.lying(motion.joints[frame])})
    elif seg.kind == "cycle":
        for frame, rows, _ in seg.keys:
            for r in rows or []:
                ok = bool(metrics_check(motion, frame, r))
                checks.append(dict(r, frame=frame, holds=ok, value=None))
        if seg.verb in ("jumping_jack",):
            peaks = metrics.hand_peaks(motion.joints[seg.start:seg.end])
            checks.append({"text": f"hands above the head {seg.info['count']} times", "value": peaks,
                           "holds": peaks == seg.info["count"]})
        if seg.verb == "wave":
            side = seg.info.get("side") or "left"
            for side in ("left", "right") if side == "both" else (side,):
                above = float(np.mean(motion.joints[seg.start:seg.end, J[f"{side}_wrist"], 2] >
                                      motion.joints[seg.start:seg.end, J["head"], 2]))
                checks.append({"text": f"{side} hand above the head while waving", "value": round(above, 3),
                               "holds": above > 0.5})
    elif seg.kind in ("locomotion", "turn"):
        pel = motion.joints[seg.start:seg.end, 0, :2]
        shape = seg.info.get("shape")
        if shape in ("circle", "line"):
            ps = metrics.path_shape(pel, shape, bool(seg.info.get("clockwise", True)))
            checks.append({"text": f"root path is a {'clockwise ' if shape == 'circle' and seg.info.get('clockwise') else ''}"
                                   f"{shape}", "holds": ps["holds"], "value": ps})
        end = seg.path[-1]
        d = float(np.linalg.norm(pel[-1] - end))
        checks.append({"text": "reaches the end of its path", "value": round(d, 3), "holds": d < 0.25})
        if seg.info.get("goal_object"):
            obj = motion.scene.object(seg.info["goal_object"])
            tw = metrics.toward(pel, obj.mesh().centroid[:2])
            checks.append({"text": f"toward {obj.name}", "value": tw, "holds": tw["holds"]})
        if seg.verb == "climb":
            z = motion.joints[seg.start:seg.end, 0, 2]
            checks.append({"text": "climbs (the pelvis rises by 0.3 m or more)", "value": round(float(z[-1] - z[0]), 3),
                           "holds": bool(z[-1] - z[0] > 0.3)})
        rep["gait"] = {k: seg.info[k] for k in ("cadence_steps_per_min", "speed_m_s", "step_length_m") if k in seg.info}
    rep["checks"] = checks
    rep["holds"] = all(c["holds"] for c in checks)
    return rep


def metrics_check(motion: Motion, frame: int, row: dict) -> bool:
    a, rel, b, margin = row["spec"]
    d = motion.joints[frame, J[a], 2] - motion.joints[frame, J[b], 2]
    return d > margin if rel == "above" else d < -margin


def retime(arrays: dict, segments: list, pairs: list, n: int):
    """Resample the initial motion to `n` frames (the same path and key states, faster or slower)."""
    T = len(arrays["transl"])
    src = np.linspace(0, T - 1, n)
    lo = np.floor(src).astype(int)
    hi = np.minimum(lo + 1, T - 1)
    w = src - lo
    near = np.round(src).astype(int)
    out = {}
    for key, v in arrays.items():
        if key in ("global_orient", "body_pose", "left_hand_pose", "right_hand_pose"):
            res = np.zeros((n, v.shape[1]), np.float32)
            for i in range(n):
                res[i] = slerp_rotvecs(v[lo[i]].reshape(-1, 3), v[hi[i]].reshape(-1, 3), np.array([w[i]]))[0].reshape(-1)
            out[key] = res
        elif key == "transl":
            out[key] = (v[lo] * (1 - w[:, None]) + v[hi] * w[:, None]).astype(np.float32)
        else:
            out[key] = v[near]
    scale = (n - 1) / max(T - 1, 1)

    def f(i):
        return int(round(i * scale))

    for seg in segments:
        seg.start, seg.end = f(seg.start), max(f(seg.start) + 1, f(seg.end - 1) + 1)
        seg.keys = [(f(fr), rows, st) for fr, rows, st in seg.keys]
    pairs = [(f(fr), a, b, d) for fr, a, b, d in pairs]
    for seg in segments:
        for fr, _, st in seg.keys:
            if st is not None:
                out["pin"][fr] = max(out["pin"][fr], 6.0)
    return out, segments, pairs

