"""`optimise(text, scene)` -> `Result`, and writing a result folder atomically."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch

from interact import __version__
from interact.errors import InteractError
from interact.optim.config import OptimConfig
from interact.optim.verify import diverse_top_k

@dataclass
class Result:
    prompt: str
    intent: object
    scene: object
    body: object
    params: dict              # smplx-style parameters of the best body, numpy (1, D)
    vertices: np.ndarray      # (V, 3) best body, world frame
    joints: np.ndarray        # (J, 3)
    candidates: dict          # every candidate's smplx-style parameters, numpy (N, D)
    rows: list                # verification rows, best first
    top_k: list               # candidate indices of the diverse top-k (best first)
    stages: list
    timings: dict
    config: OptimConfig
    caption: str = ""
    warnings: list = field(default_factory=list)

    @property
    def best(self) -> dict:
        return self.rows[0]

    @property
    def unmet(self) -> list:
        """What the prompt names that the scene lacks (each a failed check): the result does not do
        what was asked."""
        return list(self.best.get("unmet", []))

    def report(self) -> dict:
        best = self.best
        return {
            "interact_version": __version__,
            "prompt": self.prompt,
            "intent": self.intent.to_dict(),
            "warnings": self.warnings,
            "scene": {"name": self.scene.name, "id": self.scene.id, "source": self.scene.source,
                      "options": dict(getattr(self.scene, "options", {}))},
            "body": {"name": self.body.name, "kind": self.body.kind, "vertices": self.body.num_vertices},
            "caption": self.caption,
            "metrics": {k: best[k] for k in ("non_collision", "contact", "penetration_max", "penetration_mean",
                                             "self_penetration", "requested_contact_accuracy")}
            | {"text_score": best.get("text_score")},
            "checks": {"passed": best["checks_passed"], "total": best["checks_total"],
                       "relations": best["relations"], "posecodes": best["posecodes"],
                       "self_contacts": best.get("self_contacts", []), "unmet": self.unmet},
            "terms": best["terms"],
            "stages": self.stages,
            "top_k": [{"candidate": r["candidate"], "checks_passed": r["checks_passed"], "total": r["total"]}
                      for r in self.rows if r["candidate"] in self.top_k],
            "candidates": [{k: r[k] for k in ("candidate", "total", "checks_passed", "non_collision",
                                              "requested_contact_accuracy")} for r in self.rows],
            "timings": {k: round(v, 3) for k, v in self.timings.items()},
            "config": self.config.to_dict(),
        }

    def summary(self) -> str:
        b = self.best
        lines = [f"prompt     {self.prompt}",
                 f"scene      {self.scene.name}   body {self.body.name}",
                 f"posture    {self.intent.posture or '-'}   caption: {self.caption}"]
        for r in b["relations"]:
            mark = "ok " if r["holds"] else "MISS"
            lines.append(f"  [{mark}] {r['body_part']} {r['kind']} {r['object_part']}  ({100 * r['distance']:.1f} cm)")
        for t in b.get("self_contacts", []):
            mark = "ok " if t["holds"] else "MISS"
            lines.append(f"  [{mark}] {t['body_part']} {'off' if t['apart'] else 'on'} {t['surface']}  "
                         f"({100 * t['distance']:.1f} cm)")
        for p in b["posecodes"]:
            mark = "ok " if p["holds"] else "MISS"
            lines.append(f"  [{mark}] {p['text']}  (from '{p['phrase']}')")
        for u in self.unmet:
            lines.append(f"  [MISS] {u['named']} ('{u['clause']}'): {u['reason']}")
        lines.append(f"checks     {b['checks_passed']}/{b['checks_total']}   non-collision {b['non_collision']:.3f}   "
                     f"max penetration {100 * b['penetration_max']:.1f} cm   self {100 * b['self_penetration']:.1f} cm   "
                     f"contact acc "
                     f"{b['requested_contact_accuracy']:.2f}")
        for w in self.warnings:
            lines.append(f"warning    {w}")
        lines.append("time       " + "  ".join(f"{k} {v:.2f}s" for k, v in self.timings.items()))
        return "\n".join(lines)

    def body_mesh(self):
        import trimesh

        return trimesh.Trimesh(self.vertices, self.body.faces, process=False)

    def save(self, out: str | Path, overwrite: bool = False, draw=None) -> Path:
        """Write the result folder atomically (`interact.result.save_result`); an existing folder is
        replaced only with `overwrite`. `draw(result, folder)` adds pictures, e.g.
        `interact.viz.preview.draw_preview`."""
        from interact.result import save_result

        return save_result(self, out, overwrite, draw)


def optimise(text: str, scene, body=None, config: OptimConfig | str | None = None, device: str = "cpu",
             seed: int | None = None, candidates: int | None = None, iters: int | None = None,
             top_k: int | None = None, progress: bool = False, gender: str = "neutral") -> Result:
    """Place a body in `scene` (a `Scene` or a name/path) doing what `text` says."""
    from interact.body import BodyModel
    from interact.optim.solver import solve
    from interact.scene import Scene
    from interact.text.language.parse import parse

    timings = {}
    t_start = time.perf_counter()
    if not isinstance(text, str) or not text.strip():
        raise InteractError("the prompt is empty; say what the body should do, e.g. 'sitting on the bench'", arg="text")
    cfg = config if isinstance(config, OptimConfig) else OptimConfig.load(config)
    if seed is not None:
        cfg.seed = seed
    if candidates is not None:
        if candidates < 1:
            raise InteractError("candidates must be at least 1", arg="candidates")
        cfg.candidates = candidates
    if top_k is not None:
        if top_k < 1:
            raise InteractError("top_k must be at least 1", arg="top_k")
        cfg.top_k = top_k
    if iters is not None and iters < 1:
        raise InteractError(f"iters must be at least 1 (got {iters})", arg="iters")
    if iters is not None:  # scale every stage to this total
        total = sum(s.iters for s in cfg.stages)
        for s in cfg.stages:
            s.iters = max(1, round(s.iters * iters / total))
    device = check_device(device)
    t0 = time.perf_counter()
    scene = scene if isinstance(scene, Scene) else Scene.load(scene)
    timings["scene"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    body = BodyModel.load(body, gender).to(device)
    timings["body"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    intent = parse(text, scene)
    timings["parse"] = time.perf_counter() - t0
    if not intent.relations and not intent.pose_phrases and intent.posture is None:
        if intent.missing:
            raise InteractError(f"nothing in scene {scene.name} can satisfy {text!r}: it names "
                                f"{intent.missing[0]['named']!r}, which scene {scene.name} lacks")
        raise InteractError(f"nothing in {text!r} could be turned into a pose or a contact in scene "
                            f"{scene.name}; name an action or an object part (interact scenes lists them)")
    params, problem, rows, order, stages, out = solve(intent, scene, body, cfg, device, progress, timings)
    best = rows[0]["candidate"]
    smplx_all = to_smplx_params(body, params)
    if problem.text is not None:
        with torch.no_grad():
            scores = problem.text.score(out.joints)
        for r in rows:
            r["text_score"] = float(scores[r["candidate"]])
    unmet = [{"named": m["named"], "clause": m["clause"], "holds": False,
              "reason": m["reason"]} for m in intent.missing]
    for r in rows:   # what the prompt names and the scene lacks stays a failed check
        r["unmet"] = unmet
        r["checks_total"] += len(unmet)
    from interact.text.pose.captioner import caption_body

    cap = caption_body(body, out.joints[best], out.vertices[best])
    result = Result(
        prompt=text, intent=intent, scene=scene, body=body,
        params={k: v[best:best + 1] for k, v in smplx_all.items()},
        vertices=out.vertices[best].cpu().numpy(), joints=out.joints[best].cpu().numpy(),
        candidates=smplx_all, rows=rows, top_k=diverse_top_k(order, params, cfg.top_k),
        stages=stages, timings=timings, config=cfg, caption=cap,
        warnings=list(getattr(intent, "warnings", [])))
    timings["total"] = time.perf_counter() - t_start
    return result


def check_device(device) -> str:
    """`device` as a string torch accepts, or a one-line InteractError (CUDA asked for but absent)."""
    try:
        dev = torch.device(device)
    except (RuntimeError, TypeError):
        raise InteractError(f"unknown device {device!r}; use cpu or cuda", arg="device") from None
    if dev.type == "cuda":
        if not torch.cuda.is_available():
            raise InteractError(f"device {device} asked but no CUDA device is available "
                                f"(torch {torch.__version__}); use device cpu", arg="device")
        if dev.index is not None and dev.index >= torch.cuda.device_count():
            raise InteractError(f"device {device}: only {torch.cuda.device_count()} CUDA device(s) here",
                                arg="device")
    elif dev.type != "cpu":
        raise InteractError(f"unsupported device {device!r}; use cpu or cuda", arg="device")
    return str(dev)


def to_smplx_params(body, params: dict) -> dict[str, np.ndarray]:
    """Optimiser parameters -> smplx-style arrays such that `body(**p)` reproduces the world vertices."""
    from interact.body.rotations import matrix_to_axis_angle, rot6d_to_matrix

    R = rot6d_to_matrix(params["orient6d"])
    out = {"global_orient": matrix_to_axis_angle(R), "body_pose": params["body_pose"], "transl": params["transl"],
           "betas": torch.zeros(params["transl"].shape[0], body.num_betas, device=params["transl"].device)}
    if "hands" in params:
        out["left_hand_pose"], out["right_hand_pose"] = params["hands"][:, :45], params["hands"][:, 45:]
    if body.kind == "smpl":
        out["body_pose"] = torch.cat([out["body_pose"], out["body_pose"].new_zeros(out["body_pose"].shape[0], 6)], 1)
    return {k: v.detach().cpu().numpy().astype(np.float32) for k, v in out.items()}
