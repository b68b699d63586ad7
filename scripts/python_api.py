#!/usr/bin/env python3
"""Prints docs/python-api.md, the Python package's reference, from its docstrings.

    PYTHONPATH=build/python python3 scripts/python_api.py > docs/python-api.md
"""

import inspect

import twin

HEADER = """# The `twin` Python package: reference

Generated from the package's docstrings by `scripts/python_api.py`; the guide is
[python.md](python.md).
"""


def signature(obj):
    try:
        return str(inspect.signature(obj))
    except (TypeError, ValueError):
        return "(...)"


def heading(level, text):
    # a signature too long for one line of the reference wraps after its commas
    line = f"{'#' * level} `{text}`"
    if len(line) <= 120:
        return line + "\n"
    out, current = [], f"{'#' * level} `"
    for part in text.split(", "):
        if len(current) + len(part) + 3 > 118:
            out.append(current.rstrip() + "`")
            current = "`"
        current += part + ", "
    out.append(current[:-2] + "`")
    return " \\\n".join(out) + "\n"


def section(name, obj):
    lines = []
    if inspect.isclass(obj):
        lines.append(heading(2, f"class twin.{name}{signature(obj) if not issubclass(obj, BaseException) else ''}"))
        lines.append(inspect.getdoc(obj) or "")
        for attr, member in obj.__dict__.items():
            if attr.startswith("_") or not callable(member):
                continue
            lines.append("\n" + heading(3, f"{name}.{attr}{signature(member)}"))
            lines.append(inspect.getdoc(member) or "")
    else:
        lines.append(heading(2, f"twin.{name}{signature(obj)}"))
        lines.append(inspect.getdoc(obj) or "")
    return "\n".join(lines).rstrip() + "\n"


def main():
    parts = [HEADER]
    for name in twin.__all__:
        if name == "spaces":
            continue
        parts.append(section(name, getattr(twin, name)))
    parts.append(section("spaces.Box", twin.spaces.Box))
    print("\n".join(parts), end="")


if __name__ == "__main__":
    main()
