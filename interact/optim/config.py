"""Optimisation presets: YAML files in `configs/` (default.yaml, fast.yaml, ...)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields
from pathlib import Path

from interact import CONFIG_DIR, io
from interact.errors import InteractError


@dataclass
class Stage:
    name: str
    iters: int
    lr: float
    vertices: int | None = None      # reduced vertex count; None = the full mesh
    params: tuple = ("transl", "orient", "body_pose")  # which parameter groups move
    hands: bool | str = False        # also optimise finger poses: True when a hand contact is asked,
                                     # "fingertips" only when fingertips must touch one by one
    keep: int | None = None          # after this stage, keep only this many best candidates
    anneal: float = 1.0              # the learning rate's share left at the stage's last iteration
                                     # (cosine decay): the bodies settle instead of ending mid-bounce


@dataclass
class Weights:
    contact: float = 60.0
    palm: float = 20.0
    on_surface: float = 400.0
    penetration: float = 3000.0
    floating: float = 300.0
    gravity: float = 1.0
    balance: float = 20.0
    upright: float = 50.0
    limits: float = 30.0
    pose_reg: float = 0.1
    prior: float = 0.03
    text: float = 3.0
    alignment: float = 0.5
    hand_reg: float = 0.5
    self_penetration: float = 1000.0


@dataclass
class OptimConfig:
    candidates: int = 16
    top_k: int = 3
    seed: int = 0
    penetration_margin: float = 0.004   # keep vertices this far outside surfaces
    threads: int = 1                    # torch CPU threads while solving (small ops: 1 is fastest here)
    processes: int = 2                  # 2: the joint and pose terms in a second process, on a second core
                                        # (Linux CPU; `interact.optim.joint_terms`); 1: all in this one
    alignment_copies: int = 2           # noisy copies the pose encoder's score is averaged over
    physics: bool = False               # re-rank the final candidates by a MuJoCo stability check (interact.physics)
    stages: list[Stage] = field(default_factory=lambda: [
        Stage("place", 40, 0.04, vertices=600, keep=10),
        Stage("pose", 60, 0.02, vertices=1500, keep=6, hands="fingertips"),
        Stage("refine", 30, 0.01, vertices=4000, hands=True, anneal=0.3),
    ])
    weights: Weights = field(default_factory=Weights)

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, raw: dict, source: str = "config") -> "OptimConfig":
        raw = dict(raw or {})
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(raw) - known)
        if unknown:
            raise InteractError(f"{source}: unknown key(s) {', '.join(unknown)}; known: {', '.join(sorted(known))}")
        cfg = cls()
        for key, value in raw.items():
            if key == "stages":
                try:
                    value = [Stage(**{**s, "params": tuple(s.get("params", Stage.params))}) for s in value]
                except TypeError as exc:
                    raise InteractError(f"{source}: bad stage entry ({exc})") from None
                bad = [s.name for s in value if s.hands not in (True, False, "fingertips")]
                if bad:
                    raise InteractError(f"{source}: stage {bad[0]!r}: hands must be true, false or fingertips")
                bad = [s for s in value if not isinstance(s.iters, int) or s.iters < 1]
                if bad:
                    raise InteractError(f"{source}: stage {bad[0].name!r}: iters must be a whole number of at "
                                        f"least 1 (got {bad[0].iters!r})")
            elif key == "weights":
                bad = sorted(set(value) - {f.name for f in fields(Weights)})
                if bad:
                    raise InteractError(f"{source}: unknown weight(s) {', '.join(bad)}")
                value = Weights(**{**asdict(cfg.weights), **value})
            setattr(cfg, key, value)
        return cfg

    @classmethod
    def load(cls, name_or_path: str | None = None) -> "OptimConfig":
        """A preset name (`default`, `fast`, `quality`) or a YAML file path."""
        if name_or_path is None:
            name_or_path = "default"
        path = Path(name_or_path)
        if not path.suffix:
            path = CONFIG_DIR / f"{name_or_path}.yaml"
        if not path.exists():
            raise InteractError(f"config {name_or_path!r} not found; use a preset (default, fast, quality) "
                                "or a YAML file path")
        return cls.from_dict(io.read_yaml(path, "config") or {}, str(path))
