"""The report of a suite run: report.md, results.csv, summary.json and grid.png in the run folder."""

from __future__ import annotations

import csv
import json
import math
import statistics
import time
from pathlib import Path

import numpy as np

from interact import measure, tolerances
from interact.body.skeleton import JOINT_ROTATIONS
from interact.motion.evaluate import METRICS as MOTION_METRICS   # motion suites' per-sample metrics

METRICS = ("non_collision", "contact", "near_contact", "requested_contact_accuracy", "penetration_max",
           "penetration_mean", "self_penetration", "text_score", "physical_stability", "root_displacement",
           "support_share")
DIVERSITY_K = (20, 50)

REFERENCES = {
    "PSI": "Y. Zhang, M. Hassan, H. Neumann, M. J. Black, S. Tang. Generating 3D People in Scenes without "
           "People. CVPR 2020.",
    "POSA": "M. Hassan, P. Ghosh, J. Tesch, D. Tzionas, M. J. Black. Populating 3D Scenes by Learning "
            "Human-Scene Interaction. CVPR 2021.",
    "COINS": "K. Zhao, S. Wang, Y. Zhang, T. Beeler, S. Tang. Compositional Human-Scene Interaction Synthesis "
             "with Semantic Control. ECCV 2022.",
    "GenZI": "L. Li, A. Dai. GenZI: Zero-Shot 3D Human-Scene Interaction Generation. CVPR 2024.",
}

DEFINITIONS = f"""\
- **Non-collision** (PSI, Zhang et al. 2020; also POSA, Hassan et al. 2021; COINS, Zhao et al. 2022;
  GenZI, Li et al. 2024): the fraction of body vertices whose scene signed distance is >= 0, per
  sample, averaged over samples. Higher is better; 1 = no vertex inside the scene.
- **Contact** (the PSI / COINS / GenZI convention): a per-sample score, 1 if *any* body vertex has
  scene SDF <= 0 (touching or inside some object or the floor) and 0 otherwise, averaged over
  samples. It is not a per-vertex fraction, and it says nothing about *which* object is touched
  (see requested-contact accuracy).
- **Near contact** (interact's own, not from the papers): 1 if any body vertex has scene SDF <= 1 cm,
  averaged over samples. The optimiser keeps bodies a few millimetres outside surfaces, so the
  strict contact score above can read 0 for a body resting on a seat; this column shows it is
  touching within 1 cm.
- **Requested-contact accuracy**: the fraction of the prompt's parsed relations (body part ->
  object part) whose body part comes within {100 * tolerances.CONTACT:.0f} cm of the object part
  (1 when a prompt requests none), averaged over samples.
- **Penetration depth**: the max and the mean of -SDF over the penetrating vertices of a sample
  (0 when none penetrate), averaged over samples; shown in cm.
- **Self-penetration** (interact's own): the largest overlap between the capsules laid along the
  body's limbs and trunk (`interact.body.self_contact`; segments one joint apart are not compared),
  averaged over samples; shown in cm.
- **Physical stability** (interact's own; `interact.physics`): the body is simulated in MuJoCo
  holding its pose with human-strength joints under gravity for 2 s; the fraction of samples whose
  root (pelvis) moves less than 5 cm and that do not fall (pelvis down more than 15 cm, head more
  than 30 cm, or the trunk turned more than 45 degrees). **Displacement**: the root's displacement
  after 2 s, averaged over samples (cm). **Support share**: the vertical contact force on the
  object parts the prompt names as a share of the body's weight (last 0.5 s), averaged over
  samples that name a part; 1 = the requested supports carry the whole body. A sample whose
  simulation failed is left out of these three.
- **Check pass rate**: the fraction of samples whose suite checks all pass (geometry, not the
  score; a prompt without suite checks passes when the optimiser's own verification, i.e. its
  requested relations, posecodes and the non-collision bar, holds in full). A failed sample
  (error) counts as not passing; the other metrics average the samples that ran.
- **Text score**: the pose-text alignment score of the final pose against the prompt (interact's
  offline alignment model); the *caption* is the final pose re-described in words.
- **Diversity** (the PSI protocol): k-means with k = 20 (and k = 50 when there are enough samples)
  over the final bodies' pose parameters (body_pose + left/right hand poses, axis-angle, radians;
  k-means++ seeding, best of 10 runs); reported are the entropy of the cluster-size histogram
  (nats; higher = more diverse, at most ln k) and the mean distance of samples to their cluster
  centre. Computed only when there are at least 2k samples.
- **Time per sample**: wall time of one sample in a warm worker (optimisation, checks, result
  files and preview); a worker's first sample, which also loads the models, is shown apart.
"""


def _mean(xs):
    xs = [x for x in xs if x is not None and not (isinstance(x, float) and math.isnan(x))]
    return float(np.mean(xs)) if xs else None


def aggregate(records: list[dict]) -> dict:
    """Means of the metrics over samples that ran, pass rate over all, timings."""
    ok = [r for r in records if r.get("status") == "ok"]
    out = {"samples": len(records), "ok": len(ok), "errors": len(records) - len(ok),
           "passed": sum(bool(r.get("passed")) for r in records)}
    out["pass_rate"] = out["passed"] / len(records) if records else None
    for k in METRICS + MOTION_METRICS:
        out[k] = _mean([r.get("metrics", {}).get(k) for r in ok])
    timed = [r for r in ok if "sample" in r.get("timings", {})]
    warm = [r["timings"]["sample"] for r in timed if r.get("worker", {}).get("warm")]
    cold = [r["timings"]["sample"] for r in timed if not r.get("worker", {}).get("warm")]
    times = warm or cold
    out["time_per_sample_s"] = _mean(times)          # warm workers where there are any
    out["time_per_sample_median_s"] = float(statistics.median(times)) if times else None
    out["first_sample_s"] = _mean(cold)              # a worker's first sample (loads the models)
    out["compute_s"] = float(sum(r["timings"]["sample"] for r in timed))
    out["sdf_build_s"] = float(sum(r["timings"].get("sdf_build", 0.0) for r in timed))
    out["optimise_s"] = _mean([r.get("timings", {}).get("optimise") for r in ok])
    return out


def diversity(out: Path, records: list[dict]) -> dict:
    """PSI diversity over the final bodies' body + hand poses (read from each result.npz)."""
    poses = []
    for r in records:
        if r.get("status") != "ok":
            continue
        f = out / "samples" / r["id"] / "result.npz"
        try:
            with np.load(f) as z:
                poses.append(np.concatenate([z[k].reshape(-1) for k in JOINT_ROTATIONS if k in z.files]))
        except (OSError, KeyError, ValueError):
            continue
    res = {"samples": len(poses), "features": "body_pose + left_hand_pose + right_hand_pose"}
    if poses and len({p.size for p in poses}) == 1:
        X = np.stack(poses)
        for k in DIVERSITY_K:
            res[f"k{k}"] = measure.diversity(X, k=k) if len(X) >= 2 * k else None
    return res


def write_report(out, suite, samples, records: dict, run_info: dict | None = None) -> dict:
    """Write report.md, results.csv, summary.json and grid.png into `out`; return the summary."""
    from interact import __version__

    out = Path(out)
    ordered = [records[s.id] for s in samples if s.id in records]
    by_scene: dict[str, list] = {}
    for r in ordered:
        by_scene.setdefault(r["scene"], []).append(r)
    prompts = []
    for i, p in enumerate(suite.prompts):
        rs = [r for r in ordered if r["prompt_index"] == i]
        if rs:
            prompts.append({"index": i, "scene": p.scene, "text": p.text, "records": rs, **aggregate(rs)})
    summary = {
        "suite": {"name": suite.name, "path": suite.path, "digest": suite.digest, "prompts": len(suite.prompts),
                  "description": suite.description},
        "interact_version": __version__,
        "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
        "body": str(suite.defaults.get("body", "default")),
        "config": (run_info or {}).get("config") or (samples[0].config if samples else None),
        "run": run_info or {},
        "overall": aggregate(ordered),
        "scenes": {s: aggregate(rs) for s, rs in sorted(by_scene.items())},
        "prompts": [{k: v for k, v in p.items() if k != "records"} for p in prompts],
        "diversity": diversity(out, ordered),
        "missing": [s.id for s in samples if s.id not in records],
        "code_versions": sorted({r["code"] for r in ordered if r.get("code")}),
    }
    _write_csv(out / "results.csv", ordered)
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=str))
    grid = write_grid(out / "grid.png", out, prompts)
    (out / "report.md").write_text(_markdown(summary, prompts, ordered, grid is not None))
    return summary


CSV_COLUMNS = ["id", "scene", "text", "sample", "seed", "status", "passed", "checks_passed", "checks_total",
               "failed_checks", *METRICS, *MOTION_METRICS, "verified", "caption", "time_s", "optimise_s", "error"]


def _write_csv(path: Path, records: list[dict]) -> None:
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_COLUMNS)
        w.writeheader()
        for r in records:
            m = r.get("metrics") or {}
            checks = r.get("checks") or []
            v = r.get("verification") or {}
            w.writerow({
                "id": r["id"], "scene": r["scene"], "text": r["text"], "sample": r["sample_index"], "seed": r["seed"],
                "status": r.get("status"), "passed": int(bool(r.get("passed"))),
                "checks_passed": sum(bool(c.get("passed")) for c in checks), "checks_total": len(checks),
                "failed_checks": "; ".join(_check_name_short(c) for c in checks if not c.get("passed")),
                **{k: _fmt(m.get(k), 5) for k in METRICS + MOTION_METRICS},
                "verified": f"{v.get('checks_passed', '')}/{v.get('checks_total', '')}" if v else "",
                "caption": r.get("caption", ""), "time_s": _fmt(r.get("timings", {}).get("sample"), 3),
                "optimise_s": _fmt(r.get("timings", {}).get("optimise"), 3), "error": r.get("error") or "",
            })


def _fmt(x, digits=3) -> str:
    return "" if x is None else f"{x:.{digits}f}"


def _cell(x, digits=3, scale=1.0) -> str:
    return "–" if x is None else f"{x * scale:.{digits}f}"


def _row(name: str, a: dict) -> str:
    rate = "–" if a["pass_rate"] is None else f"{100 * a['pass_rate']:.0f}% ({a['passed']}/{a['samples']})"
    return (f"| {name} | {a['samples']} | {a['errors']} | {rate} | {_cell(a['non_collision'])} | "
            f"{_cell(a['contact'], 2)} | {_cell(a['near_contact'], 2)} | {_cell(a['requested_contact_accuracy'], 2)} | "
            f"{_cell(a['penetration_max'], 2, 100)} | {_cell(a['penetration_mean'], 2, 100)} | "
            f"{_cell(a.get('self_penetration'), 2, 100)} | "
            f"{_cell(a['text_score'], 3)} | {_cell(a.get('physical_stability'), 2)} | "
            f"{_cell(a.get('root_displacement'), 1, 100)} | {_cell(a.get('support_share'), 2)} | "
            f"{_cell(a['time_per_sample_s'], 1)} |")


HEADER = ("| | samples | errors | pass rate | non-collision | contact | near contact | req. contact acc. | "
          "pen. max (cm) | pen. mean (cm) | self-pen. (cm) | text score | stable | displ. (cm) | support | "
          "s / sample |\n"
          "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")


def _markdown(summary: dict, prompts: list[dict], records: list[dict], grid: bool) -> str:
    s, run = summary["suite"], summary["run"]
    cfg = summary["config"] or {}
    stages = ", ".join(f"{st['name']} {st['iters']}" for st in cfg.get("stages", []))
    lines = [f"# Evaluation: suite `{s['name']}`", ""]
    if s.get("description"):
        lines += [s["description"], ""]
    lines += [
        f"- suite: `{s['path']}` (version {s['digest']}, {s['prompts']} prompts, {summary['overall']['samples']} "
        f"samples finished" + (f", {len(summary['missing'])} missing" if summary["missing"] else "") + ")",
        f"- interact {summary['interact_version']}, body `{summary['body']}`, {summary['created']}",
        f"- optimiser: {cfg.get('candidates')} candidates, stages {stages}",
    ]
    if run.get("git") or run.get("code"):
        lines.append(f"- code: git {run.get('git') or '–'}, source digest {run.get('code') or '–'}")
    if len(summary["code_versions"]) > 1:
        lines.append(f"- **warning**: the samples come from {len(summary['code_versions'])} code versions "
                     f"({', '.join(summary['code_versions'])}): a resumed run reused results made by other code; "
                     "run into a fresh folder for a clean comparison")
    if run.get("backend"):
        lines.append(f"- last run: backend {run.get('backend')}, {run.get('workers')} worker(s), "
                     f"{run.get('ran', run.get('to_run', 0))} samples run in {run.get('wall_s', 0):.1f} s wall, "
                     f"{run.get('skipped', 0)} reused from an earlier run")
    lines += ["", "## Overall", "", HEADER, _row("all", summary["overall"])]
    o = summary["overall"]
    if o.get("steps_holding") is not None:   # a motion suite
        lines += ["", "| motion | steps holding | planted skating (cm/s) | foot skating (cm/s) | max pen. (cm) | "
                  "jerk (m/s^3) |", "|---|---:|---:|---:|---:|---:|",
                  f"| all | {_cell(o['steps_holding'], 2)} | {_cell(o['planted_skating_cm_s'], 2)} | "
                  f"{_cell(o['foot_skating_cm_s'], 2)} | {_cell(o['penetration_max_m'], 2, 100)} | "
                  f"{_cell(o['jerk_m_s3'], 1)} |"]
    lines += ["", "## Per scene", "", HEADER]
    lines += [_row(name, a) for name, a in summary["scenes"].items()]
    lines += ["", "## Per prompt", "",
              "| scene | prompt | n | pass | non-coll. | req. acc. | text | caption of the final pose (sample 0) | failing |",
              "|---|---|---:|---:|---:|---:|---:|---|---|"]
    for p in prompts:
        r0 = p["records"][0]
        failing = sorted({_check_name_short(c) for r in p["records"] for c in (r.get("checks") or []) if not c.get("passed")})
        errs = sorted({r["error"] for r in p["records"] if r.get("error")})
        lines.append(f"| {p['scene']} | {_md(p['text'])} | {p['samples']} | {p['passed']}/{p['samples']} | "
                     f"{_cell(p['non_collision'])} | {_cell(p['requested_contact_accuracy'], 2)} | "
                     f"{_cell(p['text_score'])} | {_md(r0.get('caption', ''))} | "
                     f"{_md('; '.join(failing + errs))} |")
    o = summary["overall"]
    lines += ["", "## Time", "",
              f"- per sample (warm worker): mean {_cell(o['time_per_sample_s'], 2)} s, median "
              f"{_cell(o['time_per_sample_median_s'], 2)} s; optimisation alone {_cell(o['optimise_s'], 2)} s",
              f"- a worker's first sample (loads body, scenes, text model): {_cell(o['first_sample_s'], 1)} s",
              f"- SDF grids built on first use of a scene on this machine (cached on disk after): "
              f"{o['sdf_build_s']:.1f} s in all",
              f"- compute over all samples {o['compute_s']:.1f} s"
              + (f"; the last run's wall time {run.get('wall_s', 0):.1f} s for {run.get('ran', 0)} samples on "
                 f"{run.get('workers')} worker(s)" if run.get("wall_s") else "")]
    div = summary["diversity"]
    lines += ["", "## Diversity (PSI protocol)", "", f"{div['samples']} samples; features: {div['features']}.", "",
              "| k | entropy (nats) | ln k | mean distance to centre |", "|---:|---:|---:|---:|"]
    for k in DIVERSITY_K:
        d = div.get(f"k{k}")
        if d is None:
            lines.append(f"| {k} | – (needs >= {2 * k} samples) | {math.log(k):.3f} | – |")
        else:
            lines.append(f"| {k} | {d['entropy']:.3f} | {math.log(k):.3f} | {d['mean_distance']:.3f} |")
    errors = [r for r in records if r.get("status") != "ok"]
    if errors:
        lines += ["", "## Errors", ""] + [f"- `{r['id']}`: {_md(r.get('error', ''))}" for r in errors]
    lines += ["", "## Metric definitions", "", DEFINITIONS, "## References", ""]
    lines += [f"- {name}: {ref}" for name, ref in REFERENCES.items()]
    lines += ["", "## Files", "",
              "- `results.csv`: one row per sample; `summary.json`: these tables as data;"
              + (" `grid.png`: a preview per prompt;" if grid else "")
              + " `samples/<id>/`: each sample's result folder (result.npz, body.ply, scene_with_body.ply, "
                "report.json, preview.png) and `sample.json` (metrics, checks, timings).", ""]
    return "\n".join(lines)


def _md(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


# ---------------------------------------------------------------------------- grid.png
TILE_W = 540
CAPTION_H = 64
PASS_RGB, FAIL_RGB, ERROR_RGB = (46, 160, 67), (207, 34, 46), (120, 120, 120)


def write_grid(path: Path, out: Path, prompts: list[dict]) -> Path | None:
    """One tile per prompt: its preview (a passing sample's when there is one) under a caption
    with the scene, the prompt and a coloured PASS/FAIL line. None when there is nothing to show."""
    from PIL import Image, ImageDraw, ImageFont

    if not prompts:
        return None
    font = ImageFont.load_default(size=15)
    bold = ImageFont.load_default(size=16)
    cols = min(len(prompts), 3 if len(prompts) <= 12 else 4 if len(prompts) <= 40 else 5)
    tile_w = TILE_W if cols <= 3 else 480
    tiles = []
    for p in prompts:
        recs = p["records"]
        pick = next((r for r in recs if r.get("passed")), None) or next(
            (r for r in recs if r.get("status") == "ok"), recs[0])
        img = None
        f = out / "samples" / pick["id"] / "preview.png"
        if f.is_file():
            try:
                img = Image.open(f).convert("RGB")
            except OSError:
                img = None
        h = round(tile_w * img.height / img.width) if img is not None else round(tile_w * 480 / 1680)
        tile = Image.new("RGB", (tile_w, h + CAPTION_H), "white")
        if img is not None:
            tile.paste(img.resize((tile_w, h), Image.LANCZOS), (0, CAPTION_H))
        d = ImageDraw.Draw(tile)
        if img is None:
            msg = (pick.get("error") or "no preview")[:200]
            _text(d, (10, CAPTION_H + 10), msg, font, ERROR_RGB, tile_w - 20, 4)
        colour = PASS_RGB if p["passed"] == p["samples"] else (ERROR_RGB if p["ok"] == 0 else FAIL_RGB)
        verdict = "PASS" if p["passed"] == p["samples"] else ("ERROR" if p["ok"] == 0 else "FAIL")
        line = f"{verdict} {p['passed']}/{p['samples']}"
        if p["non_collision"] is not None:
            line += f"   non-coll {p['non_collision']:.3f}"
        failing = sorted({_check_name_short(c, where=False) for r in recs for c in (r.get("checks") or [])
                          if not c.get("passed")})
        if failing:
            line += "   failed: " + ", ".join(failing)
        _text(d, (8, 4), f"{p['scene']}: {p['text']}", font, (20, 20, 20), tile_w - 16, 2)
        _text(d, (8, CAPTION_H - 22), line, bold, colour, tile_w - 16, 1)
        d.rectangle([0, 0, tile_w - 1, tile.height - 1], outline=colour, width=3)
        tiles.append(tile)
    rows = math.ceil(len(tiles) / cols)
    th = max(t.height for t in tiles)
    gap = 6
    grid = Image.new("RGB", (cols * tile_w + (cols + 1) * gap, rows * th + (rows + 1) * gap), (235, 235, 235))
    for i, t in enumerate(tiles):
        r, c = divmod(i, cols)
        grid.paste(t, (gap + c * (tile_w + gap), gap + r * (th + gap)))
    tmp = path.with_name(f".{path.name}.tmp")
    grid.save(tmp, format="PNG", optimize=True)
    tmp.replace(path)
    return path


def _check_name_short(c: dict, where: bool = True) -> str:
    """A failed check's name with its main target, e.g. `relation right_hand`, `near piano.keys`."""
    name = str(c.get("check"))
    spec = c.get("spec") or {}
    target = spec.get("body_part") or spec.get("joint") or spec.get("joints") or spec.get("orientation")
    if isinstance(target, list):
        target = "/".join(str(t) for t in target[:2])
    where = (spec.get("object_part") or spec.get("part")) if where else None
    text = " ".join(str(t) for t in (name, target) if t)
    return f"{text}->{where}" if where and target else (f"{text} {where}" if where else text)


def _text(draw, xy, text: str, font, fill, width: int, max_lines: int) -> None:
    """Word-wrapped text within `width` pixels, at most `max_lines` lines (the last one cut with ...)."""
    words, lines, cur = text.split(), [], ""
    for w in words:
        trial = f"{cur} {w}".strip()
        if draw.textlength(trial, font=font) <= width or not cur:
            cur = trial
        else:
            lines.append(cur)
            cur = w
    if cur:
        lines.append(cur)
    if len(lines) > max_lines or (lines and draw.textlength(lines[-1], font=font) > width):
        lines = lines[:max_lines]
        while lines[-1] and draw.textlength(lines[-1] + "...", font=font) > width:
            lines[-1] = lines[-1][:-1]
        lines[-1] += "..."
    x, y = xy
    for ln in lines:
        draw.text((x, y), ln, fill=fill, font=font)
        y += font.size + 3
