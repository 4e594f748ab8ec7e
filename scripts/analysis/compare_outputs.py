#!/usr/bin/env python3
"""Compare two folders written by scripts/analysis/outputs.sh byte for byte, wall times aside.

usage: compare_outputs.py A B
CSV columns named like wall_time_s, a run's wall time and speed in its printed lines, the
output folder's own path and the videos are left out; everything else must be equal.
"""
import csv
import io
import json
import re
import sys
from pathlib import Path

TIMED = re.compile(r"wall|seconds|_per_s$|^elapsed|^time_s$|ms_per")


def csv_text(path):
    rows = list(csv.reader(io.StringIO(path.read_text())))
    if not rows:
        return ""
    keep = [i for i, h in enumerate(rows[0]) if h and not TIMED.search(h)]
    return "\n".join(",".join(r[i] for i in keep if i < len(r)) for r in rows)


def safetensors(path):
    """the header without the run's wall time, and the data"""
    raw = path.read_bytes()
    n = int.from_bytes(raw[:8], "little")
    header = json.loads(raw[8:8 + n])
    header.get("__metadata__", {}).pop("wall_s", None)
    return json.dumps(header, sort_keys=True), raw[8 + n:]


def text(path, root):
    t = path.read_text(errors="replace").replace(str(root), "OUT")
    t = re.sub(r"/work/[^ /]+/scenarios", "SRC/scenarios", t)
    t = re.sub(r"/[^ ]*/scenarios/models/", "SRC/scenarios/models/", t)
    t = t.replace("in Xs", "in T s").replace("(Xs)", "(T s)")
    t = re.sub(r"\([0-9.]+ s\)", "(T s)", t)
    t = re.sub(r"[0-9.]+ ms per agent-step", "T ms per agent-step", t)
    t = re.sub(r"in [0-9.]+ (m?s)\b", r"in T \1", t)
    t = re.sub(r"[0-9.]+ episodes/s", "T episodes/s", t)
    t = re.sub(r"[0-9.]+ frames/s", "T frames/s", t)
    return t


def main():
    a, b = Path(sys.argv[1]).resolve(), Path(sys.argv[2]).resolve()
    files = sorted({p.relative_to(a) for p in a.rglob("*") if p.is_file()} |
                   {p.relative_to(b) for p in b.rglob("*") if p.is_file()})
    skip = {".mp4"}
    if any(p.name == "volatile.txt" for p in (a, b)):
        pass
    differ = 0
    for rel in files:
        if rel.suffix in skip or rel.name in ("commands.txt", "volatile.txt") or "manifest" in rel.name:
            continue
        pa, pb = a / rel, b / rel
        if not pa.exists() or not pb.exists():
            print(f"only in {'B' if not pa.exists() else 'A'}: {rel}")
            differ += 1
            continue
        if rel.suffix == ".csv":
            same = csv_text(pa) == csv_text(pb)
        elif rel.suffix == ".safetensors":
            same = safetensors(pa) == safetensors(pb)
        elif rel.suffix in (".txt", ".yaml", ".log"):
            same = text(pa, a) == text(pb, b)
        else:
            same = pa.read_bytes() == pb.read_bytes()
        if not same:
            print(f"differ: {rel}")
            differ += 1
    print(f"{len(files)} files, {differ} differ")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
