"""``pipechain`` as a process: the script, a closed pipe, and no Z3 on the decide path."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.processes

SPEC = {"chain": {"lengths": ["5"], "turns": [], "exit": "right"},
        "start": {"y0": "1/2", "slope": "1", "heading": "up"}}


def test_python_m_cli_decides(tmp_path):
    path = tmp_path / "spec.json"
    path.write_text(json.dumps(SPEC))
    proc = subprocess.run([sys.executable, "-m", "cli", "decide", str(path)],
                          capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["outcome"] == "exit"


def test_the_pipechain_script_is_installed():
    script = Path(sys.executable).with_name("pipechain")
    if not script.exists():
        script = Path(shutil.which("pipechain") or "pipechain")
    proc = subprocess.run([str(script), "--help"], capture_output=True, text=True,
                          timeout=120, check=False)
    assert proc.returncode == 0
    assert "Exit status" in proc.stdout


def test_a_closed_pipe_ends_quietly(tmp_path):
    big = tmp_path / "big.jsonl"
    big.write_text((json.dumps(SPEC) + "\n") * 3000)  # far more than a pipe buffer
    proc = subprocess.Popen([sys.executable, "-m", "cli", "decide", str(big)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert proc.stdout is not None
    assert proc.stderr is not None
    first = proc.stdout.readline()
    proc.stdout.close()  # as `| head -1` does
    with proc.stderr:
        err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 1
    assert json.loads(first)["outcome"] == "exit"
    assert err == "", err


DECIDE_WITHOUT_Z3 = """
import sys
import solver.numbers.parse
import solver.engine
assert "z3" not in sys.modules, "solver.numbers.parse / solver.engine loaded z3"
from cli.main import main
status = main(["decide", sys.argv[1]])
assert status == 0, status
assert "z3" not in sys.modules, "pipechain decide loaded z3"
import solver
solver.prove  # the facade still gives the Z3 names, on first use
assert "z3" in sys.modules
"""


def test_decide_does_not_load_z3(tmp_path):
    path = tmp_path / "spec.json"
    path.write_text(json.dumps(SPEC))
    proc = subprocess.run([sys.executable, "-c", DECIDE_WITHOUT_Z3, str(path)],
                          capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["outcome"] == "exit"
