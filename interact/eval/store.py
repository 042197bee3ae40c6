"""The run folder: each finished sample is `OUT/samples/<id>/` (its result files and
sample.json), written atomically; reading back what is finished makes runs resumable."""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

from interact.eval.suite import Sample
from interact.io import atomic_folder

SAMPLE_FILE = "sample.json"


def write_sample(samples_dir: Path, record: dict, files: dict) -> Path:
    """Write `samples_dir/<id>/` (the result files and sample.json) atomically, replacing an
    earlier record of the same sample."""
    final = Path(samples_dir) / record["id"]
    with atomic_folder(final, overwrite=True) as tmp:
        for name, data in files.items():
            (tmp / name).write_bytes(data)
        with open(tmp / SAMPLE_FILE, "w") as f:
            json.dump(record, f, indent=2, default=str)
            f.flush()
            os.fsync(f.fileno())
    return final


def read_record(folder: Path) -> dict | None:
    """A finished sample's record, or None (absent or unreadable)."""
    try:
        return json.loads((folder / SAMPLE_FILE).read_text())
    except (OSError, ValueError):
        return None


def finished_records(out, samples: list[Sample], retry_failed: bool = False, match_key: bool = True) -> dict[str, dict]:
    """id -> record for the samples already finished under `out` with the same key (inputs; any
    key unless `match_key`); failed ones count as finished unless `retry_failed`."""
    sdir = Path(out) / "samples"
    done = {}
    for s in samples:
        rec = read_record(sdir / s.id)
        if rec and (rec.get("key") == s.key or not match_key) and (rec.get("status") == "ok" or not retry_failed):
            done[s.id] = rec
    return done


def clean_partials(samples_dir: Path) -> int:
    """Remove the hidden temporaries a killed run left behind."""
    n = 0
    for p in samples_dir.glob(".*"):
        if p.is_dir() and (".tmp-" in p.name or ".old-" in p.name):
            shutil.rmtree(p, ignore_errors=True)
            n += 1
    return n
