"""Result folders: the one writer and reader of what `interact optimise --out DIR` leaves, and
the one ranking of candidates.

A folder holds `result.npz` (smplx-style parameters of the best body, its `vertices`, `joints`,
`faces`, every candidate's parameters as `candidates_<name>` with `candidates_total` and
`candidates_checks_passed`, and `top_k`), `body.ply`, `scene_with_body.ply`, `report.json` and,
drawn by the caller, `preview.png`.

    from interact.result import read_result
    r = read_result("out/piano")          # r.scene, r.body, r.params, r.vertices, r.candidates, r.pose(i)
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from interact.errors import InteractError
from interact.io import atomic_folder, jsonable

RESULT_FILES = ("result.npz", "body.ply", "scene_with_body.ply", "report.json", "preview.png")
BODY_RGBA = (230, 140, 90, 255)
SCENE_RGBA = (170, 170, 180, 255)


def rank(checks_passed, totals) -> list[int]:
    """Candidate indices best first: more verified checks first, then the lower objective total.
    Either may be None (unknown); with both unknown the saved order stands."""
    n = len(checks_passed) if checks_passed is not None else (len(totals) if totals is not None else 0)
    c = np.zeros(n, int) if checks_passed is None else np.asarray(checks_passed)
    t = np.zeros(n) if totals is None else np.asarray(totals, float)
    return sorted(range(n), key=lambda i: (-int(c[i]), float(t[i])))


# ------------------------------------------------------------------------------------ writing
def save_result(result, out: str | Path, overwrite: bool = False,
                draw: Callable[[object, Path], None] | None = None) -> Path:
    """Write `result` (an `interact.optim.Result`) as a folder, atomically: everything goes to a
    temporary folder beside `out`, moved into place when complete. `draw(result, folder)` adds
    pictures (the caller's: this module draws nothing)."""
    with atomic_folder(out, overwrite) as tmp:
        write_files(result, tmp)
        if draw is not None:
            draw(result, tmp)
    return Path(out)


def write_files(result, folder: Path) -> None:
    """result.npz, body.ply, scene_with_body.ply and report.json into an existing `folder`."""
    import trimesh

    arrays = dict(result.params)
    arrays.update(vertices=result.vertices.astype(np.float32), joints=result.joints.astype(np.float32),
                  faces=result.body.faces.astype(np.int64), top_k=np.asarray(result.top_k))
    for k, v in result.candidates.items():
        arrays[f"candidates_{k}"] = v
    by_index = sorted(result.rows, key=lambda r: r["candidate"])
    arrays["candidates_total"] = np.array([r["total"] for r in by_index])
    arrays["candidates_checks_passed"] = np.array([r["checks_passed"] for r in by_index])
    np.savez(folder / "result.npz", **arrays)
    body = trimesh.Trimesh(result.vertices, result.body.faces, process=False)
    body.visual.vertex_colors = np.tile(BODY_RGBA, (len(body.vertices), 1)).astype(np.uint8)
    body.export(folder / "body.ply")
    scene_mesh = result.scene.mesh()
    scene_mesh.visual.vertex_colors = np.tile(SCENE_RGBA, (len(scene_mesh.vertices), 1)).astype(np.uint8)
    trimesh.util.concatenate([scene_mesh, body]).export(folder / "scene_with_body.ply")
    (folder / "report.json").write_text(json.dumps(jsonable(result.report()), indent=2))


# ------------------------------------------------------------------------------------ reading
@dataclass
class ResultFolder:
    """A result read back: its scene and body model, the best body and every candidate."""

    folder: Path
    report: dict                          # report.json ({} when only a result.npz was given)
    scene: object                         # interact.scene.Scene
    body: object                          # interact.body.BodyModel
    params: dict                          # best body, smplx-style name -> (1, D)
    vertices: np.ndarray                  # (V, 3) best body as saved, world frame
    joints: np.ndarray                    # (J, 3)
    candidates: dict                      # smplx-style name -> (N, D)
    best: int                             # index of the saved best body among the candidates
    order: list                           # candidate indices best first
    totals: np.ndarray | None             # (N,) objective totals, or None
    checks_passed: np.ndarray | None      # (N,) verified checks, or None
    _posed: dict = field(default_factory=dict, repr=False)

    @property
    def prompt(self) -> str:
        return self.report.get("prompt", "")

    @property
    def intent(self) -> dict:
        return self.report.get("intent") or {}

    @property
    def relations(self) -> list[dict]:
        """Checked relations (body_part, object_part, kind) of the prompt."""
        rels = (self.report.get("checks") or {}).get("relations") or self.intent.get("relations") or []
        return [{k: r[k] for k in ("body_part", "object_part", "kind")} for r in rels]

    @property
    def requested_parts(self) -> list[str]:
        return sorted({r["object_part"] for r in self.intent.get("relations", [])} & set(self.scene.part_names()))

    @property
    def self_contacts(self) -> list[dict]:
        """Checked body-to-body contacts (body_part, surface, apart) of the prompt."""
        rows = (self.report.get("checks") or {}).get("self_contacts") or []
        return [{k: r.get(k) for k in ("body_part", "surface", "apart")} for r in rows]

    @property
    def rows(self) -> list[dict]:
        """The best body's saved verification, as `interact.eval.checks` reads a result's rows."""
        checks = self.report.get("checks") or {}
        return [dict(self.report.get("metrics") or {}, relations=checks.get("relations", []),
                     posecodes=checks.get("posecodes", []), self_contacts=checks.get("self_contacts", []))]

    @property
    def count(self) -> int:
        return len(next(iter(self.candidates.values())))

    def pose(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """World vertices (V,3) and joints (J,3) of candidate `i`, posed with the body model."""
        if i not in self._posed:
            import torch

            with torch.no_grad():
                out = self.body(**{k: torch.as_tensor(v[i:i + 1]) for k, v in self.candidates.items()})
            self._posed[i] = (out.vertices[0].cpu().numpy(), out.joints[0].cpu().numpy())
        return self._posed[i]


def read_result(path, scene=None, body=None) -> ResultFolder:
    """Read a result folder (or a result.npz, with `scene` when no report.json sits beside it).
    `scene`: a Scene or a name/path, overriding the report's; `body`: a BodyModel, a model file or
    'default' (a result made with another body than the default needs it)."""
    from interact.body import BodyModel
    from interact.scene import Scene

    path = Path(path).expanduser()
    if not path.exists():
        raise InteractError(f"{path} does not exist: give an `interact optimise` output folder, or a result.npz "
                            "and its scene")
    npz_path = path / "result.npz" if path.is_dir() else path
    if not npz_path.is_file():
        raise InteractError(f"{path} has no result.npz: give a folder written by `interact optimise`")
    folder = npz_path.parent
    report = {}
    if (folder / "report.json").is_file():
        try:
            report = json.loads((folder / "report.json").read_text())
        except ValueError as exc:
            raise InteractError(f"{folder / 'report.json'} is not valid JSON ({exc}); rerun interact optimise") from None
    try:
        with np.load(npz_path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except Exception as exc:
        raise InteractError(f"{npz_path} is not a readable .npz ({type(exc).__name__}); rerun interact optimise") from None

    options = {}
    if scene is None:
        info = report.get("scene") or {}
        scene = info.get("source") if info.get("source") and Path(info["source"]).exists() else info.get("name")
        options = info.get("options") or {}          # how a mesh file was placed (up, scale, on_floor)
        if not scene:
            raise InteractError(f"{npz_path} has no report.json naming its scene: give the scene", arg="scene")
    scene = scene if isinstance(scene, Scene) else Scene.load(scene, **options)
    made_with = (report.get("body") or {}).get("name")
    model = BodyModel.load(body)
    if body in (None, "default") and made_with and made_with != model.name:
        raise InteractError(f"{npz_path} was made with body {made_with}, not the default body: give that body's "
                            "model file", arg="body")

    dims = model.param_dims()
    candidates = {k[len("candidates_"):]: np.asarray(v, np.float32) for k, v in arrays.items()
                  if k.startswith("candidates_") and k[len("candidates_"):] in dims}
    params = {k: np.asarray(v, np.float32).reshape(1, -1) for k, v in arrays.items() if k in dims}
    if not candidates:  # no candidates saved: the best body alone
        candidates = dict(params)
    if not candidates:
        raise InteractError(f"{npz_path} holds no body parameters (global_orient, body_pose, transl...): "
                            "give a result.npz written by interact optimise")
    sizes = {len(v) for v in candidates.values()}
    if len(sizes) != 1:
        raise InteractError(f"{npz_path}: candidate arrays have different lengths {sorted(sizes)}; rerun interact optimise")
    n = sizes.pop()
    if "vertices" in arrays and arrays["vertices"].shape[0] != model.num_vertices:
        raise InteractError(f"{npz_path} has {arrays['vertices'].shape[0]} vertices but the body model has "
                            f"{model.num_vertices}: give the body model the result was made with", arg="body")

    def per_candidate(name, dtype):
        v = arrays.get(name)
        return np.asarray(v, dtype) if v is not None and len(v) == n else None

    totals, checks = per_candidate("candidates_total", float), per_candidate("candidates_checks_passed", int)
    order = rank(checks, totals) if totals is not None or checks is not None else list(range(n))
    best = _best_index(arrays, params, candidates, order)
    if not params:
        params = {k: v[best:best + 1] for k, v in candidates.items()}
    result = ResultFolder(folder=folder, report=report, scene=scene, body=model, params=params,
                          vertices=np.zeros((0, 3), np.float32), joints=np.zeros((0, 3), np.float32),
                          candidates=candidates, best=best, order=order, totals=totals, checks_passed=checks)
    if "vertices" in arrays and "joints" in arrays:
        result.vertices = np.asarray(arrays["vertices"], np.float32)
        result.joints = np.asarray(arrays["joints"], np.float32)
    else:
        result.vertices, result.joints = result.pose(best)
    return result


def _best_index(arrays: dict, params: dict, candidates: dict, order: list[int]) -> int:
    """The candidate whose parameters equal the saved best body's (else the saved top-k's first,
    else the top-ranked one)."""
    keys = [k for k in candidates if k in params]
    if keys:
        gap = sum(np.abs(candidates[k] - params[k]).max(1) for k in keys)
        i = int(np.argmin(gap))
        if gap[i] < 1e-5:
            return i
    top = arrays.get("top_k")
    if top is not None and len(top):
        return int(top[0])
    return order[0]
