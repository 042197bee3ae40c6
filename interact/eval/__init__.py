"""Evaluation: the field's standard metrics, suites of (scene, prompt) pairs, batch runs, reports.

    from interact.eval import evaluate, load_suite
    summary = evaluate("public", "out/eval", workers=2, backend="local", config="fast")
    summary["overall"]["pass_rate"], summary["overall"]["non_collision"]

Modules: `checks` (geometric checks of a result), `suite` (suite YAML -> samples), `task` (one
sample: optimise, check, record), `store` (the run folder, atomic and resumable), `backends`
(local pool / Ray), `runner` (the run), `report` (report.md, results.csv, summary.json,
grid.png). The metrics themselves live in `interact.measure`; the command is
`interact.cli.evaluate`. Heavy dependencies load on first use.
"""

from interact import lazy_exports

__all__ = ["evaluate", "load_suite", "suite_names", "Suite", "Sample", "write_report", "run_checks"]

_LAZY = {
    "evaluate": "interact.eval.runner", "load_suite": "interact.eval.suite", "suite_names": "interact.eval.suite",
    "Suite": "interact.eval.suite", "Sample": "interact.eval.suite", "write_report": "interact.eval.report",
    "run_checks": "interact.eval.checks",
}


__getattr__ = lazy_exports(__name__, _LAZY)
