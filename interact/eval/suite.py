"""Evaluation suites: YAML lists of (scene, prompt, samples, checks) with defaults.

```yaml
name: public                      # optional; defaults to the file name
defaults: {body: default, config: fast, seed: 0, samples: 1}
prompts:
  - {scene: bench, text: "sitting on the bench", samples: 4, checks: [...]}
include: [public]                 # optional: other suites' prompts first (their own defaults ignored)
```

A suite over sentences that may not be shipped reads them at load time: `sentences: PATH` (a
TSV with `id` and `text` columns; relative to the working directory, else to the repository
root) and `sentence: ID/N` (the N-th sentence of clip ID) in place of a prompt's `text`. Without
the file, loading it raises `SuiteUnavailable` (an `InteractError`): the suite is skipped.

`config` is a preset name (`configs/NAME.yaml`), a YAML path, or a mapping `{preset: fast,
candidates: 4, iters: 40, ...}` (OptimConfig keys over the preset; `iters` scales the stages).
Sample `j` of a prompt has seed `defaults.seed + j` (or the prompt's own `seed` + j), so every
backend and worker count gives the same per-sample results. A sample's id is stable under
reordering the suite: scene, a slug of the prompt, a short hash of both, and the sample index.
"""

from __future__ import annotations

import hashlib
import json
import re
from dataclasses import dataclass, field
from pathlib import Path

from interact import io
from interact.checks import KINDS
from interact.errors import InteractError
from interact.optim.config import CONFIG_DIR, OptimConfig
from interact.scene.load import PLACEMENT_KEYS

SUITES_DIR = CONFIG_DIR / "suites"
_DEFAULT_KEYS = {"body", "config", "seed", "samples"}
_PROMPT_KEYS = {"scene", "placement", "text", "samples", "checks", "seed", "id", "tags", "sentence"}
_SUITE_KEYS = {"name", "description", "defaults", "prompts", "include", "kind", "sentences"}


class SuiteUnavailable(InteractError):
    """The suite reads its sentences from a file that is not here."""


def suite_names() -> list[str]:
    """The suites shipped in `configs/suites/`."""
    return sorted(p.stem for p in SUITES_DIR.glob("*.yaml"))


@dataclass
class Prompt:
    scene: str
    text: str
    samples: int
    checks: list
    seed: int
    tags: list = field(default_factory=list)
    id: str | None = None
    placement: dict = field(default_factory=dict)   # a mesh-file scene's up / scale / on_floor


@dataclass
class Sample:
    """One unit of work: a prompt in a scene with a seed, the resolved optimiser config and the
    checks. Plain data (a dict via `to_dict`) so it travels to worker processes and Ray tasks."""

    id: str
    prompt_index: int
    sample_index: int
    scene: str
    text: str
    seed: int
    body: str
    config: dict
    checks: list
    tags: list
    kind: str = "pose"
    placement: dict = field(default_factory=dict)

    @property
    def key(self) -> str:
        """What the result depends on: a finished sample is reused only when its key matches."""
        parts = [self.scene, self.text, self.seed, self.body, self.config, self.checks]
        if self.placement:
            parts.append(self.placement)
        if self.kind != "pose":
            parts.append(self.kind)
        blob = json.dumps(parts, sort_keys=True, default=str)
        return hashlib.sha256(blob.encode()).hexdigest()[:16]

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__} | {"key": self.key}


@dataclass
class Suite:
    name: str
    path: str
    defaults: dict
    prompts: list[Prompt]
    description: str = ""
    digest: str = ""          # sha256 prefix of the suite file (the suite's version)
    kind: str = "pose"

    def validate_scenes(self) -> None:
        """Load each scene once and check that it exists and has the parts the checks name, so a
        typo fails before any optimisation."""
        from interact.scene import Scene

        scenes = {}
        for i, p in enumerate(self.prompts):
            where = f"{self.path}: prompts[{i}] ({p.scene}: {p.text!r})"
            key = (p.scene, json.dumps(p.placement, sort_keys=True))
            if key not in scenes:
                try:
                    scenes[key] = Scene.load(p.scene, **p.placement)
                except InteractError as exc:
                    raise InteractError(f"{where}: {exc}") from None
            if self.kind == "pose":
                _validate_checks(p.checks, where, scenes[key])

    def samples(self, limit: int | None = None, config=None) -> list[Sample]:
        """Every sample in suite order (prompt by prompt); `limit` keeps the first N; `config`
        (a preset name, path, mapping or OptimConfig) replaces the suite's default config."""
        cfg = resolve_config(config if config is not None else self.defaults.get("config", "default"))
        cfg_dict = cfg.to_dict()
        body = str(self.defaults.get("body", "default"))
        out = []
        for i, p in enumerate(self.prompts):
            base = p.id or _prompt_id(p.scene, p.text)
            for j in range(p.samples):
                out.append(Sample(id=f"{base}__s{j}", prompt_index=i, sample_index=j, scene=p.scene,
                                  text=p.text, seed=p.seed + j, body=body, config=cfg_dict, checks=p.checks,
                                  tags=list(p.tags), kind=self.kind, placement=dict(p.placement)))
        return out[:limit] if limit is not None else out


def _slug(text: str, n: int = 40) -> str:
    s = re.sub(r"[^a-z0-9]+", "_", text.lower()).strip("_")
    return s[:n].rstrip("_") or "prompt"


def _prompt_id(scene: str, text: str) -> str:
    h = hashlib.sha1(f"{scene}\n{text}".encode()).hexdigest()[:6]
    return f"{_slug(scene, 24)}__{_slug(text)}__{h}"


def resolve_config(spec) -> OptimConfig:
    """An OptimConfig from a preset name / YAML path, a mapping over a preset, or an OptimConfig."""
    if isinstance(spec, OptimConfig):
        return OptimConfig.from_dict(spec.to_dict())
    if spec is None or isinstance(spec, (str, Path)):
        return OptimConfig.load(None if spec is None else str(spec))
    if not isinstance(spec, dict):
        raise InteractError(f"suite config must be a preset name, a YAML path or a mapping, got {spec!r}")
    raw = dict(spec)
    base = OptimConfig.load(raw.pop("preset", "default"))
    iters = raw.pop("iters", None)
    cfg = OptimConfig.from_dict({**base.to_dict(), **raw}, "suite config")
    if iters is not None:
        total = sum(s.iters for s in cfg.stages)
        for s in cfg.stages:
            s.iters = max(1, round(s.iters * int(iters) / total))
    return cfg


def load_suite(name_or_path) -> Suite:
    """A suite by name (`configs/suites/NAME.yaml`) or a YAML file path."""
    path = Path(str(name_or_path)).expanduser()
    if not path.is_file():
        named = SUITES_DIR / f"{name_or_path}.yaml"
        if not named.is_file():
            raise InteractError(f"unknown suite {name_or_path!r}: no such file and not in configs/suites/ "
                                f"(suites: {', '.join(suite_names()) or 'none'})")
        path = named
    raw, text = _read(path)
    included = []
    for inc in raw.get("include") or []:
        ipath = path.parent / f"{inc}" if (path.parent / f"{inc}").is_file() else SUITES_DIR / f"{inc}.yaml"
        if not ipath.is_file():
            raise InteractError(f"{path}: included suite {inc!r} not found (suites: {', '.join(suite_names())})")
        iraw, itext = _read(ipath)
        if iraw.get("include"):
            raise InteractError(f"{ipath}: an included suite cannot include others")
        included += iraw["prompts"]
        text += itext
    raw["prompts"] = included + list(raw.get("prompts") or [])
    if raw.get("sentences"):
        _fill_sentences(raw, path)
    if not raw["prompts"]:
        raise InteractError(f"{path}: a suite is a mapping with a non-empty `prompts:` list "
                            "(see interact/eval/suite.py)")
    defaults = dict(raw.get("defaults") or {})
    bad = sorted(set(defaults) - _DEFAULT_KEYS)
    if bad:
        raise InteractError(f"{path}: unknown default(s) {', '.join(bad)} (known: {', '.join(sorted(_DEFAULT_KEYS))})")
    kind = str(raw.get("kind", "pose"))
    if kind not in KINDS:
        raise InteractError(f"{path}: kind must be one of {', '.join(KINDS)}, got {kind!r}")
    seed = _int(defaults.get("seed", 0), path, "defaults.seed")
    samples = _int(defaults.get("samples", 1), path, "defaults.samples", minimum=1)
    prompts, seen = [], {}
    for i, p in enumerate(raw["prompts"]):
        where = f"{path}: prompts[{i}]"
        if not isinstance(p, dict) or not p.get("scene") or not str(p.get("text", "")).strip():
            raise InteractError(f"{where}: each prompt needs `scene:` and `text:`")
        bad = sorted(set(p) - _PROMPT_KEYS)
        if bad:
            raise InteractError(f"{where}: unknown key(s) {', '.join(bad)} (known: {', '.join(sorted(_PROMPT_KEYS))})")
        checks = p.get("checks") or []
        if not isinstance(checks, list):
            raise InteractError(f"{where}: `checks` must be a list")
        _validate_checks(checks, where, kind=kind)
        placement = p.get("placement") or {}
        if not isinstance(placement, dict) or set(placement) - set(PLACEMENT_KEYS):
            raise InteractError(f"{where}: `placement` takes {', '.join(PLACEMENT_KEYS)} (how a mesh file is placed), "
                                f"got {placement!r}")
        prompt = Prompt(scene=str(p["scene"]), text=str(p["text"]).strip(), placement=dict(placement),
                        samples=_int(p.get("samples", samples), where, "samples", minimum=1), checks=checks,
                        seed=_int(p.get("seed", seed), where, "seed"), tags=list(p.get("tags") or []),
                        id=_slug(str(p["id"]), 60) if p.get("id") else None)
        pid = prompt.id or _prompt_id(prompt.scene, prompt.text)
        if pid in seen:
            raise InteractError(f"{where}: the same scene and text as prompts[{seen[pid]}]; "
                                "raise `samples:` instead of repeating a prompt")
        seen[pid] = i
        prompts.append(prompt)
    return Suite(name=str(raw.get("name") or path.stem), path=str(path), defaults={**defaults, "seed": seed,
                 "samples": samples}, prompts=prompts, description=str(raw.get("description", "")),
                 digest=hashlib.sha256(text.encode()).hexdigest()[:12], kind=kind)


def _fill_sentences(raw: dict, path: Path) -> None:
    """Each prompt's `sentence: ID/N` becomes its `text`, read from the suite's `sentences` file."""
    import csv

    rel = Path(str(raw["sentences"]))
    found = [q for q in (rel, path.resolve().parents[2] / rel) if q.is_file()]
    if not found:
        raise SuiteUnavailable(f"{path}: its sentences are read from {rel}, which is not here (the project's shared "
                               "data); the suite is skipped")
    by_id: dict[str, list[str]] = {}
    with open(found[0], newline="") as f:
        for row in csv.DictReader(f, delimiter="\t", quoting=csv.QUOTE_NONE):
            by_id.setdefault(row["id"], []).append(row["text"])
    for i, p in enumerate(raw["prompts"]):
        if not isinstance(p, dict) or "sentence" not in p:
            continue
        ref = str(p["sentence"])
        cid, _, n = ref.partition("/")
        texts = by_id.get(cid, [])
        if not n.isdigit() or int(n) >= len(texts):
            raise InteractError(f"{path}: prompts[{i}]: sentence {ref!r} is not in {found[0]} (write ID/N: the N-th "
                                f"sentence of clip ID; clip {cid!r} has {len(texts)})")
        p["text"] = texts[int(n)]
        p.setdefault("id", f"{cid}_{n}")


def _read(path: Path) -> tuple[dict, str]:
    text = path.read_text()
    raw = io.read_yaml(path, "suite", text) or {}
    if not isinstance(raw, dict) or not isinstance(raw.get("prompts", []), list) or not (
            raw.get("prompts") or raw.get("include")):
        raise InteractError(f"{path}: a suite is a mapping with a non-empty `prompts:` list "
                            "(see interact/eval/suite.py)")
    bad = sorted(set(raw) - _SUITE_KEYS)
    if bad:
        raise InteractError(f"{path}: unknown key(s) {', '.join(bad)} (known: {', '.join(sorted(_SUITE_KEYS))})")
    return raw, text


def _validate_checks(checks: list, where: str, scene=None, kind: str = "pose") -> None:
    from interact.checks import validate_checks

    try:
        validate_checks(checks, scene=scene, kind=kind)
    except InteractError as exc:
        raise InteractError(f"{where}: {exc}") from None


def _int(value, where, key, minimum=None) -> int:
    try:
        v = int(value)
        if v != value and not isinstance(value, str):
            raise ValueError
    except (TypeError, ValueError):
        raise InteractError(f"{where}: `{key}` must be an integer, got {value!r}") from None
    if minimum is not None and v < minimum:
        raise InteractError(f"{where}: `{key}` must be at least {minimum}, got {v}")
    return v
