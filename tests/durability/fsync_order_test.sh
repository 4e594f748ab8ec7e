#!/usr/bin/env bash
# The order of the system calls that publish camx's files, read off strace: every file renamed
# into place (CSV files, models, checkpoints, state, manifests, traces, the sweep file's copy,
# PNG figures, MP4 videos) is fsynced before its rename and its directory after it, and a
# training run syncs its log before each state file that names the log's rows.
# usage: fsync_order_test.sh CAMX SOURCE_DIR
set -euo pipefail
camx=$(realpath "${1:?usage: fsync_order_test.sh CAMX SOURCE_DIR}")
src=$(cd "${2:?}" && pwd)
command -v strace >/dev/null || { echo "SKIP: strace not found (scripts/setup.sh --test installs it)"; exit 77; }
tmp=$(mktemp -d /tmp/camx-fsync.XXXXXX)
tmp=$(cd "$tmp" && pwd -P)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"

traced() {  # traced NAME ARGS...: camx ARGS under strace into NAME.strace
  local name=$1
  shift
  # (LeakSanitizer cannot run under ptrace: an instrumented build's leak check is off here)
  ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" \
    strace -f -qq -y -o "$tmp/$name.strace" -e trace=openat,fsync,fdatasync,rename,renameat,renameat2 \
    "$camx" "$@" >"$tmp/$name.out" 2>&1 || { cat "$tmp/$name.out"; echo "FAIL: camx $*"; exit 1; }
}

cat >"$tmp/train.yaml" <<'YAML'
env: car
seed: 3
episodes: 16
hidden: 16
layers: 3
max_steps: 30
candidates: 100
update_every: 4
updates: 2
batch: 16
validate_every: 8
validation_scenes: 2
YAML
cat >"$tmp/sweep.yaml" <<YAML
env: car
setting: static
methods: [cam, greedy]
model: $src/scenarios/models/car.safetensors
grid:
  obstacles: [0, 5]
cases: 2
max_steps: 20
candidates: 100
traces:
  cases: [0]
  video: true
YAML
traced eval eval --agents 4 --cases 2 --max-steps 20 --candidates 100 --out "$tmp/eval" \
  --video "$tmp/eval/case0.mp4" --quiet
traced train train "$tmp/train.yaml" --out "$tmp/train" --quiet
traced sweep sweep "$tmp/sweep.yaml" --out "$tmp/sweep" --quiet
traced plot plot "$tmp/sweep" --out "$tmp/sweep/figure.png"

/usr/bin/python3 - "$tmp" <<'PY'
import os, re, sys
tmp = sys.argv[1]
fail = []
kinds = set()
for name in ("eval", "train", "sweep", "plot"):
    calls = [l.split(None, 1)[1] if l[:1].isdigit() else l for l in open(f"{tmp}/{name}.strace")]
    synced = []      # (index, path) of fsyncs
    renames = []     # (index, from, to)
    for i, c in enumerate(calls):
        m = re.match(r'f(?:data)?sync\(\d+<([^>]*)>\)\s*=\s*0', c)
        if m:
            synced.append((i, m.group(1)))
        m = re.match(r'rename(?:at2?)?\((?:[^,]*, )?"([^"]+)", (?:[^,]*, )?"([^"]+)"[^)]*\)\s*=\s*0', c)
        if m:
            renames.append((i, os.path.abspath(m.group(1)), os.path.abspath(m.group(2))))
    if not renames:
        fail.append(f"{name}: no rename seen")
    for i, a, b in renames:
        kinds.add(os.path.splitext(b)[1] or os.path.basename(b))
        if not any(j < i and p == a for j, p in synced):
            fail.append(f"{name}: {a} renamed onto {b} without an fsync of it before")
        d = os.path.dirname(b)
        if not any(j > i and p == d for j, p in synced):
            fail.append(f"{name}: {d} not fsynced after {b} was renamed into it")
    if name == "train":
        log = f"{tmp}/train/train_log.csv"
        for i, a, b in renames:
            if b.endswith("/state.safetensors"):
                last_append = max((j for j, c in enumerate(calls[:i]) if f'"{log}"' in c and "O_APPEND" in c), default=-1)
                if last_append >= 0 and not any(last_append < j < i and p == log for j, p in synced):
                    fail.append(f"train: the log was not synced before {b}")
want = {".csv", ".safetensors", ".json", ".png", ".mp4", ".md", ".yaml"}
if not want <= kinds:
    fail.append(f"files of kinds {sorted(want - kinds)} were not published (saw {sorted(kinds)})")
print("\n".join(fail) if fail else f"ok: {sorted(kinds)}")
sys.exit(1 if fail else 0)
PY
