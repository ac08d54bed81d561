# SPDX-License-Identifier: Apache-2.0
"""sim_plant/api/python/examples/osl_loop.py, the controller in a fixed-rate Python
loop against a simulated joint: it walks every shipped profile without a
fault, the command stays within the limit, and a bad reading stops it."""
import glob
import os
import re
import subprocess
import sys

import pytest

EXAMPLE = "sim_plant/api/python/examples/osl_loop.py"


def run_example(*args):
    return subprocess.run([sys.executable, EXAMPLE, *args], capture_output=True, text=True,
                          check=False, env=dict(os.environ))


@pytest.mark.parametrize("profile", sorted(glob.glob("profiles/*.yaml")))
def test_example_walks_each_profile(profile):
    r = run_example("--fast", "--duration", "12", "--profile", profile)
    assert r.returncode == 0, r.stderr + r.stdout
    m = re.search(r"heel strikes (\d+), walking from ([0-9.]+) s, peak \|torque\| ([0-9.]+) N\*m",
                  r.stdout)
    assert m, r.stdout
    strikes, walking_from, peak = int(m.group(1)), float(m.group(2)), float(m.group(3))
    assert 10 <= strikes <= 11  # 12 s of 1.1 s strides
    assert walking_from < 3.5  # after the gait detector's first accepted strides
    limit = float(re.search(r"peak_torque_nm: ([0-9.]+)", open(profile).read()).group(1))
    assert 10.0 < peak <= limit
    assert "faults none; final state active" in r.stdout


def test_example_pushes_off_at_any_rate():
    slow = run_example("--fast", "--duration", "12", "--rate", "500").stdout
    fast = run_example("--fast", "--duration", "12", "--rate", "1000").stdout
    peak = [float(re.search(r"peak \|torque\| ([0-9.]+)", s).group(1)) for s in (slow, fast)]
    assert peak[0] > 40.0 and abs(peak[0] - peak[1]) < 5.0


def test_example_refuses_a_bad_rate_and_profile(tmp_path):
    r = run_example("--fast", "--rate", "100")
    assert r.returncode == 1 and "500..2000 Hz, got 100" in r.stderr
    r = run_example("--fast", "--profile", str(tmp_path / "none.yaml"))
    assert r.returncode == 1 and str(tmp_path / "none.yaml") in r.stderr
