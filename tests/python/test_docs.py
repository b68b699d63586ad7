"""docs/python-api.md is what scripts/python_api.py makes of the package's docstrings."""

import os
import subprocess
import sys

from conftest import ROOT


def test_the_api_reference_is_the_packages_docstrings():
    made = subprocess.run([sys.executable, str(ROOT / "scripts" / "python_api.py")], capture_output=True, text=True,
                          check=True, env=os.environ).stdout
    shipped = (ROOT / "docs" / "python-api.md").read_text()
    assert made == shipped, "docs/python-api.md is stale: PYTHONPATH=build/python python3 scripts/python_api.py"


def test_the_readmes_example_runs_and_prints_what_it_says():
    text = (ROOT / "README.md").read_text()
    block = text.split("## From Python", 1)[1].split("```python\n", 1)[1].split("```", 1)[0]
    out = subprocess.run([sys.executable, "-c", block], cwd=ROOT, capture_output=True, text=True, env=os.environ,
                         timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["ok", "0.0"]
