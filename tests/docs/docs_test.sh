#!/usr/bin/env bash
# The documentation checked against camx itself:
#   site:     mkdocs build --strict (dead links, pages missing from the nav, bad Markdown fail)
#   current:  docs/reference/{commands,keys,python}.md equal what scripts/docs/reference.sh
#             makes now, and every public name of the Python module has a docstring
#   commands: every camx command in a sh block of README.md and docs/ parses with camx's own
#             flag parser (the command with --help appended), and the shipped files it names
#             exist; README.md is at most 300 lines
# usage: docs_test.sh site|current|commands SOURCE_DIR BUILD_DIR
set -euo pipefail
mode=${1:?usage: docs_test.sh site|current|commands SOURCE_DIR BUILD_DIR}
src=$(cd "${2:?}" && pwd)
build=$(cd "${3:?}" && pwd)
tmp=$(mktemp -d /tmp/camx-docs.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

case "$mode" in
  site)
    command -v mkdocs >/dev/null || { echo "SKIP: mkdocs not found (scripts/setup.sh --test installs it)"; exit 77; }
    (cd "$src" && mkdocs build --strict --quiet --site-dir "$tmp/site") || fail "mkdocs build --strict"
    [ -f "$tmp/site/reference/keys/index.html" ] || fail "the site has no key reference"
    ;;
  current)
    [ -n "$(ls "$build"/python/camx*.so 2>/dev/null)" ] ||
      { echo "SKIP: no Python module in $build/python (the Python API page needs it)"; exit 77; }
    bash "$src/scripts/docs/reference.sh" "$build" "$tmp" >/dev/null
    for page in commands keys python; do
      diff -u "$src/docs/reference/$page.md" "$tmp/$page.md" >"$tmp/$page.diff" ||
        fail "docs/reference/$page.md is not current (run scripts/docs/reference.sh build):
$(head -40 "$tmp/$page.diff")"
    done
    PYTHONPATH="$build/python" /usr/bin/python3 "$src/scripts/docs/python_api.py" --check ||
      fail "public names of the module without a docstring"
    ;;
  commands)
    lines=$(wc -l <"$src/README.md")
    [ "$lines" -le 300 ] || fail "README.md has $lines lines (at most 300)"
    # the README's links into the docs and its images exist (the site build checks the rest)
    for f in $(grep -o '](docs/[^)#]*' "$src/README.md" | sed 's/^](//' | sort -u); do
      [ -e "$src/$f" ] || fail "README.md links $f, which does not exist"
    done
    checked=0
    while IFS=$'\t' read -r where cmd; do
      # build/camx ARGS or camx ARGS, a trailing comment dropped
      args=${cmd#build/}
      args=${args#camx }
      args=${args%%#*}
      # shellcheck disable=SC2086
      out=$(cd "$src" && "$build/camx" $args --help 2>&1) ||
        fail "$where: '$cmd' does not parse: $out"
      for f in $(grep -o 'scenarios/[A-Za-z0-9_./-]*\.\(yaml\|safetensors\|urdf\)' <<<"$args" || true); do
        [ -e "$src/$f" ] || fail "$where: '$cmd' names $f, which is not in the source tree"
      done
      checked=$((checked + 1))
    done < <(cd "$src" && /usr/bin/python3 - <<'PY'
import glob, re
files = ["README.md"] + sorted(glob.glob("docs/**/*.md", recursive=True))
for f in files:
    lang = None
    for n, line in enumerate(open(f, encoding="utf-8"), 1):
        m = re.match(r"^\s*```(\w*)", line)
        if m:
            lang = m.group(1) if lang is None else None
            continue
        s = line.strip()
        if lang in ("sh", "bash") and re.match(r"^(build/)?camx\s", s):
            print(f"{f}:{n}\t{s}")
PY
)
    [ "$checked" -ge 10 ] || fail "only $checked commands found in the docs"
    echo "checked $checked commands"
    ;;
  *) fail "unknown mode $mode" ;;
esac
echo "docs ($mode): ok"
