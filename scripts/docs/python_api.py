"""The Python API reference (docs/reference/python.md) from the camx module's own docstrings.

usage: PYTHONPATH=build/python /usr/bin/python3 scripts/docs/python_api.py [--check]
  prints the page; --check instead lists every public name without a docstring (exit 1 if any)
"""
import inspect
import sys

import camx


def public(obj):
    return [n for n in sorted(vars(obj)) if not n.startswith("_")]


def doc_of(obj):
    """(signature lines, text) of a pybind11 or Python docstring."""
    doc = inspect.getdoc(obj) or ""
    lines = doc.splitlines()
    sigs = []
    while lines and "(" in lines[0] and "->" in lines[0] or (lines and lines[0].startswith("Overloaded")):
        sigs.append(lines.pop(0))
        while lines and not lines[0].strip():
            lines.pop(0)
    return sigs, "\n".join(lines).strip()


def entries():
    """(qualified name, object) of every public name: module functions, classes, their members."""
    out = []
    for name in public(camx):
        obj = getattr(camx, name)
        if name == "__version__":
            continue
        out.append((name, obj))
        if inspect.isclass(obj):
            for m in public(obj):
                out.append((f"{name}.{m}", inspect.getattr_static(obj, m)))
    return out


def text_of(obj):
    if isinstance(obj, property):
        return obj.__doc__ or ""
    return doc_of(obj)[1]


def main():
    if "--check" in sys.argv:
        missing = [n for n, o in entries() if not text_of(o).strip()]
        for n in missing:
            print(f"camx.{n} has no docstring")
        sys.exit(1 if missing else 0)
    print("# Python API\n")
    print("Generated from the docstrings of the `camx` module "
          "(`scripts/docs/python_api.py`); the [Python guide](../guide/python.md) shows them "
          "at work.\n")
    print(f"`camx.__version__` is the version of the camx the module was built with "
          f"(`camx --version` prints the same).\n")
    for name, obj in entries():
        level = "###" if "." in name else "##"
        kind = ("class" if inspect.isclass(obj) else
                "property" if isinstance(obj, property) else "function")
        print(f"{level} `camx.{name}` ({kind})\n")
        if isinstance(obj, property):
            print((obj.__doc__ or "").strip() + "\n")
            continue
        sigs, text = doc_of(obj)
        if sigs:
            print("```python")
            for s in sigs:
                print(s)
            print("```\n")
        if text:
            print(text + "\n")


if __name__ == "__main__":
    main()
