"""The wheel carries data/: build it, install it into a fresh venv, run ``sgm sass validate``."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from sass.schema import WORKBOOKS

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_wheel_ships_data_and_validates(tmp_path):
    dist = tmp_path / "dist"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "build",
            "--wheel",
            "--no-isolation",
            "--outdir",
            str(dist),
            str(ROOT),
        ],
        check=True,
        capture_output=True,
    )
    wheel = next(dist.glob("*.whl"))
    names = zipfile.ZipFile(wheel).namelist()
    for book in WORKBOOKS:
        assert f"sass/_data/{book}" in names
    assert not any("provenance" in n for n in names)
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    py = venv / "bin" / "python"
    # numpy & co. come from this interpreter's site-packages through a .pth file, so the test
    # runs offline; they are appended to sys.path, after the venv's own copy of the toolkit.
    purelib = subprocess.run(
        [str(py), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
        check=True,
        capture_output=True,
        text=True,
    )
    outer = [p for p in sys.path if p.endswith("site-packages")]
    (Path(purelib.stdout.strip()) / "outer.pth").write_text("\n".join(outer) + "\n")
    subprocess.run(
        [str(py), "-m", "pip", "install", "--quiet", "--no-deps", "--no-index", str(wheel)],
        check=True,
        capture_output=True,
    )
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "SGM_DATA")}
    where = subprocess.run(
        [str(py), "-c", "import sass; print(sass.default_data_dir())"],
        cwd=tmp_path,
        env=env,
        check=True,
        capture_output=True,
        text=True,
    )
    assert Path(where.stdout.strip()).is_relative_to(venv)
    out = subprocess.run(
        [str(venv / "bin" / "sgm"), "sass", "validate"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("OK: 7 DOFs")
    # the tasks ship next to the workbooks: plan one from the installed package
    assert "sass/_data/tasks/lift-middle-shelf.toml" in names
    planned = subprocess.run(
        [
            str(venv / "bin" / "sgm"),
            "plan",
            "lift-top-shelf",
            "--agent",
            "M50",
            "--json",
            "--out",
            str(tmp_path / "out"),
        ],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
    )
    assert planned.returncode == 0, planned.stderr
    assert '"status": "reached"' in planned.stdout
    assert (tmp_path / "out" / "path.png").stat().st_size > 10_000
