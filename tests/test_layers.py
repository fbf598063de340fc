"""The house rules that keep the layers apart (ARCHITECTURE.md, docs/architecture.md)."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def imports(package: str) -> set[str]:
    out = set()
    for path in (ROOT / package).rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                out |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                out.add(node.module.split(".")[0])
    return out


def test_data_flows_one_way():
    """sass never imports sgm or cli; sgm never imports cli."""
    assert not imports("sass") & {"sgm", "cli"}
    assert "cli" not in imports("sgm")


def test_plotting_leaves_the_callers_backend_alone():
    code = (
        "import matplotlib; matplotlib.use('svg'); import numpy as np; "
        "from sass import agent_from_spec; from sass.plots import curve_figure; "
        "a = agent_from_spec('M50'); curve_figure(a, 'elbow', np.zeros(len(a.db.dofs))); "
        "from sgm.report import path_figure; print(matplotlib.get_backend())"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "svg"
