"""`interact evaluate`: run a suite of (scene, prompt) pairs and write a report."""

from __future__ import annotations

import argparse


def register(sub) -> None:
    p = sub.add_parser("evaluate", help="run an evaluation suite and write a report",
                       description="Run every sample of SUITE (a name in configs/suites/ or a YAML file), write "
                                   "each finished sample at once under OUT/samples/<id>/, and the report "
                                   "(report.md, results.csv, summary.json, grid.png) into OUT. Rerunning the "
                                   "same command resumes: finished samples are skipped.")
    p.add_argument("--suite", required=True, help="suite name (configs/suites/NAME.yaml) or YAML path")
    p.add_argument("--out", required=True, help="run folder (created; an existing one is resumed)")
    p.add_argument("--workers", type=int, help="parallel workers (default: CPU count; 0 = in this process)")
    p.add_argument("--backend", default="local", choices=["local", "ray"],
                   help="local: a pool of worker processes; ray: tasks on a Ray cluster")
    p.add_argument("--address", help="Ray cluster address (default: start a local Ray); its nodes need interact "
                                     "installed")
    p.add_argument("--limit", type=int, help="run only the first N samples of the suite")
    p.add_argument("--config", help="optimiser preset (default, fast, ...) or YAML, replacing the suite's")
    p.add_argument("--retry-failed", action="store_true", help="rerun samples recorded as failed")
    p.add_argument("--report-only", action="store_true", help="only rebuild the report from finished samples")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from interact.errors import InteractError
    from interact.eval.runner import evaluate
    from interact.viz.preview import draw_preview

    if args.limit is not None and args.limit < 1:
        raise InteractError("--limit must be at least 1")
    if args.workers is not None and args.workers < 0:
        raise InteractError("--workers must be 0 (in this process) or more")
    s = evaluate(args.suite, args.out, workers=args.workers, backend=args.backend, address=args.address,
                 limit=args.limit, config=args.config, progress=False if args.quiet else None,
                 retry_failed=args.retry_failed, run=not args.report_only, draw=draw_preview)
    o = s["overall"]
    rate = "–" if o["pass_rate"] is None else f"{100 * o['pass_rate']:.0f}%"
    nc = "–" if o["non_collision"] is None else f"{o['non_collision']:.3f}"
    acc = "–" if o["requested_contact_accuracy"] is None else f"{o['requested_contact_accuracy']:.2f}"
    t = "–" if o["time_per_sample_s"] is None else f"{o['time_per_sample_s']:.1f} s"
    how = ("report only" if args.report_only else
           f"{s['skipped']} reused, {s['ran']} run, {o['errors']} errors, in {s['wall_s']:.1f} s")
    print(f"suite      {s['suite']['name']}: {o['samples']}/{s['samples']} samples finished ({how})")
    print(f"pass rate  {rate} ({o['passed']}/{o['samples']})   non-collision {nc}   requested-contact acc {acc}   "
          f"time/sample {t}")
    if len(s.get("code_versions", [])) > 1:
        print(f"warning    samples from {len(s['code_versions'])} code versions (see report.md)")
    print(f"wrote      {args.out}/ (report.md, results.csv, summary.json, grid.png, samples/)")
    return 0 if not s["missing"] else 1
