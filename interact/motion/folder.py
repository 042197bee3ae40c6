"""Reading a motion folder (`interact animate --out DIR`) back: its scene, body model and frames,
shaped like `interact.result.ResultFolder` so the viewer shows frames where it shows candidates
(`count` frames, `pose(i)` frame i, `order` in time)."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from interact.errors import InteractError


@dataclass
class MotionFolder:
    folder: Path
    report: dict
    scene: object
    body: object
    params: dict                 # per-frame smplx-style parameters (T, D)
    fps: float
    planted: np.ndarray | None   # (T, 2) or None
    _posed: dict = field(default_factory=dict, repr=False)

    # what the viewer reads from a result, with frames for candidates
    totals = None
    checks_passed = None
    best = 0

    @property
    def prompt(self) -> str:
        return self.report.get("prompt", "")

    @property
    def count(self) -> int:
        return len(self.params["transl"])

    num_frames = count

    @property
    def order(self) -> list[int]:
        return list(range(self.count))

    @property
    def relations(self) -> list[dict]:
        """Every relation a step's key state checks (body_part, object_part, kind)."""
        out = []
        for s in self.report.get("steps", []):
            for r in ((s.get("key_state") or {}).get("on_frame") or {}).get("relations", []):
                rel = {k: r[k] for k in ("body_part", "object_part", "kind")}
                if rel not in out:
                    out.append(rel)
        return out

    @property
    def self_contacts(self) -> list[dict]:
        """Body-to-body contacts (body_part, surface, apart) the steps' key states check."""
        out = []
        for s in self.report.get("steps", []):
            for r in ((s.get("key_state") or {}).get("on_frame") or {}).get("self_contacts", []):
                row = {k: r.get(k) for k in ("body_part", "surface", "apart")}
                if row not in out:
                    out.append(row)
        return out

    @property
    def requested_parts(self) -> list[str]:
        return sorted({r["object_part"] for r in self.relations} & set(self.scene.part_names()))

    @property
    def vertices(self) -> np.ndarray:
        return self.pose(0)[0]

    @property
    def joints(self) -> np.ndarray:
        return self.pose(0)[1]

    def pose(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """World vertices (V,3) and joints (J,3) of frame `i` (frames posed in batches of 64)."""
        if i not in self._posed:
            import torch

            lo = (i // 64) * 64
            hi = min(lo + 64, self.count)
            with torch.no_grad():
                out = self.body(**{k: torch.as_tensor(v[lo:hi]) for k, v in self.params.items()})
            for k in range(hi - lo):
                self._posed[lo + k] = (out.vertices[k].numpy(), out.joints[k].numpy())
        return self._posed[i]

    def step_at(self, i: int) -> str:
        """The text of the step frame `i` belongs to ('' between steps)."""
        for s in self.report.get("steps", []):
            if s["frames"][0] <= i <= s["frames"][1]:
                return s["text"]
        return ""


def is_motion_folder(path) -> bool:
    path = Path(path)
    return (path / "motion.npz").is_file() if path.is_dir() else path.name.endswith(".npz") and "motion" in path.name


def read_motion(path, scene=None, body=None) -> MotionFolder:
    """Read a folder written by `interact animate` (or a motion.npz with `scene`)."""
    from interact.body import BodyModel
    from interact.motion.amass import read_npz
    from interact.scene import Scene

    path = Path(path).expanduser()
    npz = path / "motion.npz" if path.is_dir() else path
    if not npz.is_file():
        raise InteractError(f"{path} has no motion.npz: give a folder written by `interact animate`")
    report = {}
    if (npz.parent / "report.json").is_file():
        try:
            report = json.loads((npz.parent / "report.json").read_text())
        except ValueError as exc:
            raise InteractError(f"{npz.parent / 'report.json'} is not valid JSON ({exc}); rerun interact animate") from None
    if scene is None:
        scene = (report.get("scene") or {}).get("name")
        if not scene:
            raise InteractError(f"{npz} has no report.json naming its scene: give the scene", arg="scene")
    scene = scene if isinstance(scene, Scene) else Scene.load(scene)
    data = read_npz(npz)
    model = BodyModel.load(body)
    with np.load(npz, allow_pickle=False) as z:
        planted = np.asarray(z["planted"], bool) if "planted" in z.files else None
    dims = model.param_dims()
    params = {k: v for k, v in data["params"].items() if k in dims}
    return MotionFolder(folder=npz.parent, report=report, scene=scene, body=model, params=params, fps=data["fps"],
                        planted=planted)
