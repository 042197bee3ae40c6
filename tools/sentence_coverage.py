"""How much of what people write the motion reader understands: the share of clauses, over a file
of sentences, read as a step or as a modifier of the step before (`interact.motion.steps.read_clauses`).

    .venv/bin/python tools/sentence_coverage.py [--file ../shared/data/sentences/kitml.tsv] [--top 40]

The file is a TSV with a `text` column (the KIT Motion-Language sentences in ../shared). Prints the
clause and sentence shares and the clauses most often not understood.
"""

from __future__ import annotations

import argparse
import csv
import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from interact.motion.steps import read_clauses  # noqa: E402


def coverage(texts: list[str]) -> dict:
    clauses = understood = whole = 0
    missed: Counter = Counter()
    for text in texts:
        rows = read_clauses(text)
        clauses += len(rows)
        ok = [r for r in rows if r["understood"]]
        understood += len(ok)
        whole += len(ok) == len(rows)
        missed.update(r["clause"] for r in rows if not r["understood"])
    return {"sentences": len(texts), "clauses": clauses, "understood": understood,
            "clause_share": understood / max(clauses, 1), "sentence_share": whole / max(len(texts), 1), "missed": missed}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--file", default=str(ROOT.parent / "shared/data/sentences/kitml.tsv"))
    ap.add_argument("--top", type=int, default=40, help="how many of the clauses not understood to list")
    args = ap.parse_args(argv)
    path = Path(args.file)
    if not path.is_file():
        print(f"sentence_coverage: no file {path} (pass --file PATH, a TSV with a `text` column)", file=sys.stderr)
        return 2
    with open(path, newline="") as f:
        texts = [row["text"] for row in csv.DictReader(f, delimiter="\t", quoting=csv.QUOTE_NONE)]
    c = coverage(texts)
    print(f"{c['sentences']} sentences, {c['clauses']} clauses: {c['understood']} understood "
          f"({100 * c['clause_share']:.1f}%); sentences with every clause understood: {100 * c['sentence_share']:.1f}%")
    for clause, n in c["missed"].most_common(args.top):
        print(f"{n:6d}  {clause}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
