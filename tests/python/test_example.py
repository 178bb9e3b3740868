"""The user example examples/python/curvature_histogram.py runs as its docstring says."""

import os
import subprocess
import sys

import numpy as np
import pytest

import curv

pytest.importorskip("matplotlib", reason="matplotlib is not installed: the example needs it")


def run_example(source_dir, *args):
    script = source_dir / "examples" / "python" / "curvature_histogram.py"
    # The example imports curv from PYTHONPATH as a user's script would: pass ours on.
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    return subprocess.run([sys.executable, str(script), *map(str, args)], capture_output=True,
                          text=True, timeout=120, env=env, check=False)


def test_example_writes_histogram(source_dir, tmp_path, read_png):
    out = tmp_path / "hist.png"
    done = run_example(source_dir, source_dir / "examples" / "fandisk.off", out)
    assert done.returncode == 0, done.stderr
    k = curv.estimate(curv.read(str(source_dir / "examples" / "fandisk.off")))
    summary = done.stdout.splitlines()[0]
    assert f"{len(k)} vertices" in summary
    assert f"{np.mean(np.abs(k.mean[k.ok])):.4g}" in summary
    pixels = read_png(out)
    assert pixels.shape[0] > 100 and pixels.shape[1] > 100
    assert len(np.unique(pixels.reshape(-1, pixels.shape[2]), axis=0)) > 2
    assert [p.name for p in tmp_path.iterdir()] == ["hist.png"], "temporary file left behind"


def test_example_exit_code_2_on_missing_mesh(source_dir, tmp_path):
    missing = tmp_path / "missing.off"
    done = run_example(source_dir, missing, tmp_path / "x.png")
    assert done.returncode == 2
    assert str(missing) in done.stderr
    assert "Traceback" not in done.stderr
    assert not (tmp_path / "x.png").exists()


def test_example_exit_code_2_on_unwritable_output(source_dir, tmp_path):
    done = run_example(source_dir, source_dir / "examples" / "fandisk.off",
                       tmp_path / "no" / "folder" / "x.png")
    assert done.returncode == 2
    assert "cannot write" in done.stderr and "Traceback" not in done.stderr
