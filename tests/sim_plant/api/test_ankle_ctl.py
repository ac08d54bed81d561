# SPDX-License-Identifier: Apache-2.0
"""ankle_ctl (sim_plant/api/python) over libankle: profiles, the controller through
strides and faults, the SIL against ankle-sil, the API's version and
declarations. Run by tests/sim_plant/api/test_python.sh from the repository root."""
import glob
import json
import math
import re
import subprocess
import zlib

import pytest

import ankle_ctl

HEADER = "sim_plant/api/ankle_api.h"
RATE_HZ = 1000.0
STRIDE_S = 1.1
STANCE = 0.62  # of the stride


# ---- the API ----------------------------------------------------------------------------
def test_api_version_is_the_headers():
    text = open(HEADER).read()
    major = int(re.search(r"#define ANKLE_API_VERSION_MAJOR (\d+)", text).group(1))
    minor = int(re.search(r"#define ANKLE_API_VERSION_MINOR (\d+)", text).group(1))
    assert ankle_ctl.api_version() == (major, minor)
    assert ankle_ctl.API_VERSION == (major, minor)


def test_build_version_is_the_builds():
    gen = open("build/gen/version.c").read()
    assert '"%s"' % ankle_ctl.build_version() in gen
    assert ankle_ctl.build_version() not in ("", "unknown")


def test_a_missing_library_is_an_import_error(tmp_path):
    env = {"PATH": "/usr/bin:/bin", "PYTHONPATH": "sim_plant/api/python", "PYTHONDONTWRITEBYTECODE": "1",
           "ANKLE_CTL_LIBRARY": str(tmp_path / "libankle.so.1")}
    r = subprocess.run(["/usr/bin/python3", "-c", "import ankle_ctl"], capture_output=True,
                       text=True, env=env, check=False)
    assert r.returncode == 1
    assert "ImportError: ankle_ctl: cannot load libankle (%s" % (tmp_path / "libankle.so.1") \
        in r.stderr


def _header_functions():
    text = re.sub(r"/\*.*?\*/", "", open(HEADER).read(), flags=re.S)
    return set(re.findall(r"\b(ankle_\w+)\s*\(", text))


def test_cdef_and_exports_match_the_header():
    declared = _header_functions()
    assert len(declared) >= 20
    cdef = set(re.findall(r"\b(ankle_\w+)\s*\(", ankle_ctl._CDEF))
    assert cdef == declared
    nm = subprocess.run(["nm", "-D", "--defined-only", "build/libankle.so.1"],
                        capture_output=True, text=True, check=True).stdout
    exported = set(re.findall(r" T (\w+)@@ANKLE_1", nm))
    assert exported == declared


# ---- profiles -----------------------------------------------------------------------------
SHIPPED = sorted(glob.glob("profiles/*.yaml"))


def test_every_profile_is_tested():
    assert len(SHIPPED) >= 7  # the seven conditions of the study


@pytest.mark.parametrize("path", SHIPPED)
def test_shipped_profile_loads(path):
    p = ankle_ctl.Profile(path)
    name = re.search(r'^name: "(.*)"$', open(path).read(), flags=re.M).group(1)
    assert p.name == name
    assert 0 < p.torque_max_nm <= 150.0


def _signed(tmp_path, text, name="bad.yaml"):
    """text with a fresh checksum trailer (profiles/README.md), as a file."""
    body = text[:text.index("# crc32:")]
    path = tmp_path / name
    path.write_text(body + "# crc32: %08x\n" % zlib.crc32(body.encode()))
    return str(path)


def test_bad_profile_names_file_line_col(tmp_path):
    src = open("profiles/pow.yaml").read()
    lines = src.split("\n")
    row = next(i for i, l in enumerate(lines) if "angle_max_deg:" in l)
    lines[row] = lines[row].replace("angle_max_deg: 35", "angle_max_deg: 95")
    path = _signed(tmp_path, "\n".join(lines))
    with pytest.raises(ankle_ctl.ProfileError) as e:
        ankle_ctl.Profile(path)
    assert (e.value.file, e.value.line, e.value.col) == (path, row + 1, lines[row].index("95") + 1)
    assert str(e.value).startswith("%s:%d:%d: error: angle_max_deg" % (path, row + 1,
                                                                       e.value.col))
    assert "95" in str(e.value)


def test_unknown_key_and_stale_checksum(tmp_path):
    src = open("profiles/pow.yaml").read().replace("mode: powered", "mode: powered\nmood: happy")
    path = _signed(tmp_path, src, "key.yaml")
    with pytest.raises(ankle_ctl.ProfileError) as e:
        ankle_ctl.Profile(path)
    assert e.value.line == src.split("\n").index("mood: happy") + 1 and e.value.col == 1
    stale = tmp_path / "stale.yaml"
    stale.write_text(open("profiles/pow.yaml").read().replace("peak_torque_nm: 140",
                                                              "peak_torque_nm: 141"))
    with pytest.raises(ankle_ctl.ProfileError, match=r"crc32|checksum"):
        ankle_ctl.Profile(str(stale))
    with pytest.raises(ankle_ctl.ProfileError, match=re.escape(str(tmp_path / "none.yaml"))):
        ankle_ctl.Profile(str(tmp_path / "none.yaml"))


# ---- the controller -----------------------------------------------------------------------
def gait_reading(t_s):
    """A synthetic stride: foot load, angle and velocity at time t_s."""
    phase = (t_s % STRIDE_S) / STRIDE_S
    load = 750.0 * math.sin(math.pi * phase / STANCE) if phase < STANCE else 0.0
    load += 0.5 * math.sin(2 * math.pi * 37.0 * t_s)  # a live load cell moves
    g = math.exp(-((phase - 0.6) / 0.07) ** 2)
    angle = 0.05 * math.sin(2 * math.pi * phase) + 0.25 * g
    velocity = (0.05 * 2 * math.pi * math.cos(2 * math.pi * phase)
                - 0.25 * g * 2 * (phase - 0.6) / 0.07 ** 2) / STRIDE_S
    return angle, velocity, max(load, 0.0)


def walk(ctl, t0_s, seconds):
    """Step ctl through the synthetic gait; the outputs."""
    outs = []
    n = int(round(seconds * RATE_HZ))
    for k in range(n):
        t = t0_s + k / RATE_HZ
        angle, velocity, load = gait_reading(t)
        outs.append((t, ctl.step(t, angle, velocity, load)))
    return outs


@pytest.fixture(name="pow_profile")
def fixture_pow_profile():
    return ankle_ctl.Profile("profiles/pow.yaml")


def test_strides_torque_finite_bounded_and_split(pow_profile):
    ctl = ankle_ctl.Controller(pow_profile, RATE_HZ)
    ctl.enable()
    outs = walk(ctl, 0.0, 8 * STRIDE_S)
    limit = pow_profile.torque_max_nm
    assert all(math.isfinite(o.torque_nm) and abs(o.torque_nm) <= limit for _, o in outs)
    assert all(o.faults == 0 and o.state == "active" for _, o in outs)
    assert all(o.torque_ff_nm + o.torque_pd_nm == pytest.approx(o.torque_request_nm, abs=1e-9)
               for _, o in outs)
    strikes = [t for t, o in outs if o.heel_strike]
    assert 7 <= len(strikes) <= 8
    walking = [(t, o) for t, o in outs if o.walking]
    assert walking and walking[0][0] < 4 * STRIDE_S
    assert all(0.0 <= o.phase < 1.0 for _, o in walking)
    assert walking[-1][1].period_s == pytest.approx(STRIDE_S, rel=0.02)
    # the patterns push off in stance, and the command is the request when no
    # limit, rate limit or soft start shapes it
    assert max(o.torque_ff_nm for _, o in walking) > 40.0
    late = [o for t, o in walking if t > 2.0]
    same = [o for o in late if abs(o.torque_nm - o.torque_request_nm) < 1e-3]
    assert len(same) >= 0.9 * len(late)


def test_nan_angle_gives_the_safe_state_until_reset(pow_profile):
    ctl = ankle_ctl.Controller(pow_profile, RATE_HZ)
    ctl.enable()
    outs = walk(ctl, 0.0, 5 * STRIDE_S)
    t = outs[-1][0] + 1 / RATE_HZ
    _, velocity, load = gait_reading(t)
    o = ctl.step(t, float("nan"), velocity, load)
    assert o.state == "fault" and "nonfinite" in o.fault_names
    assert math.isfinite(o.torque_nm) and abs(o.torque_nm) <= 40.0  # the safe damping bound
    assert o.torque_nm == pytest.approx(-4.0 * velocity, abs=1e-3)  # kd_safe 4 N*m*s/rad
    after = walk(ctl, t + 1 / RATE_HZ, 0.5)
    assert all(x.state == "fault" and x.faults == o.faults for _, x in after)
    assert all(abs(x.torque_nm) <= 40.0 for _, x in after)
    ctl.reset()
    cleared = walk(ctl, after[-1][0] + 1 / RATE_HZ, 1.0)
    assert cleared[0][1].faults == 0 and cleared[-1][1].state == "active"


@pytest.mark.parametrize("bad_t", [float("nan"), -1.0, 0.5])
def test_bad_time_is_a_time_fault(pow_profile, bad_t):
    ctl = ankle_ctl.Controller(pow_profile, RATE_HZ)
    ctl.enable()
    walk(ctl, 1.0, 0.2)
    o = ctl.step(bad_t, 0.0, 0.0, 500.0)
    assert o.state == "fault" and o.fault_names == ["time"]
    assert o.torque_nm == 0.0 or abs(o.torque_nm) <= 40.0


@pytest.mark.parametrize("periods,faults", [(4.9, []), (5.1, ["time"])])
def test_a_loop_that_falls_behind_faults(pow_profile, periods, faults):
    """A step more than 5 periods after the previous one is a time fault."""
    ctl = ankle_ctl.Controller(pow_profile, RATE_HZ)
    walk(ctl, 0.0, 0.1)
    t = 0.1 - 1 / RATE_HZ + periods / RATE_HZ
    assert ctl.step(t, *gait_reading(t)).fault_names == faults


def test_disabled_controller_damps(pow_profile):
    ctl = ankle_ctl.Controller(pow_profile, RATE_HZ)
    outs = walk(ctl, 0.0, 3 * STRIDE_S)
    assert all(o.state == "damping" and abs(o.torque_nm) <= 40.0 for _, o in outs)
    assert any(abs(o.torque_request_nm) > 40.0 for _, o in outs)


def test_controller_rate_refused(pow_profile):
    with pytest.raises(ankle_ctl.ArgumentError, match=r"500\.\.2000 Hz, got 100"):
        ankle_ctl.Controller(pow_profile, 100)


# ---- the SIL --------------------------------------------------------------------------------
def ankle_sil(*args):
    return subprocess.run(["build/ankle-sil", *args], capture_output=True, text=True,
                          check=False)


@pytest.mark.parametrize("plant,profile,seconds,faults", [
    ("walker", "profiles/pow.yaml", 8, []),
    ("bench", "profiles/ijl.yaml", 6, ["angle-nan@4.5", "can-drop=0.01"]),
])
def test_sil_matches_ankle_sil(plant, profile, seconds, faults):
    opts = {"plant": plant, "profile": profile, "duration": seconds}
    r = ankle_ctl.run_sil(faults=faults, **opts)
    args = ["--plant", plant, "--profile", profile, "--duration", str(seconds)]
    args += [a for f in faults for a in ("--fault", f)]
    j = json.loads(ankle_sil(*args, "--json").stdout)
    for name in ("strides", "heel_strikes_detected"):  # deadline misses: the wall clock
        assert r[name] == j[name], name
    for name in ("stride_time_s", "peak_torque_nm", "net_work_j_per_stride",
                 "torque_tracking_rmse_nm", "max_abs_torque_nm", "walking_fraction"):
        assert round(r[name], 3) == pytest.approx(j[name], abs=1e-3), name
    assert r.final_state == j["final_state"]
    assert r.fault_names == j["faults"]
    assert [(f.fault, f.t_s, f.t_applied_s, f.already_safe, f.time_to_safe_ms)
            for f in r.injected] == [
        (e["fault"], e["t_s"],
         None if e["t_applied_s"] is None else pytest.approx(e["t_applied_s"], abs=1e-6),
         e["already_safe"],
         None if e["ms"] is None else pytest.approx(e["ms"], abs=1e-3))
        for e in j["time_to_safe_ms"]]
    assert len(r.injected) == len(faults)
    # how it ended and what was clipped: as ankle-sil says, exit status included
    proc = ankle_sil(*args, "--json")
    assert (r.outcome, r.outcome_why, r.exit_status) == (j["outcome"], j["outcome_why"],
                                                         proc.returncode)
    assert r.outcome == ("walked" if plant == "walker" else "fault")
    assert sorted(r.clipped) == sorted(j["clipped"])
    for cause, c in j["clipped"].items():
        got = r.clipped[cause]
        assert got["cycles"] == c["cycles"], cause
        for k in ("fraction", "max_nm", "mean_nm"):
            assert round(got[k], 3) == pytest.approx(c[k], abs=1e-3), (cause, k)
    assert r["strides"] >= 3 if plant == "walker" else True
    text = ankle_sil(*args).stdout  # a number both print
    peak = re.search(r"peak ankle torque ([-0-9.]+) N\*m", text).group(1)
    assert "%.1f" % r["peak_torque_nm"] == peak
    if plant == "walker":
        for name in ("walking_speed_m_s", "metabolic_cost_j_per_kg_m",
                     "metabolic_cost_uchida2016_j_per_kg_m",
                     "metabolic_cost_uchida2016_net_j_per_kg_m", "metabolic_cost_net_j_per_kg_m",
                     "tracking_error", "pelvis_tilt_mean_abs_deg"):
            assert r[name] == pytest.approx(j[name], abs=1e-4), name
        for leg, channels in j["tracking_rmse"].items():  # flattened: tracking_rmse_<leg>_<channel>
            for channel, v in channels.items():
                assert r["tracking_rmse_%s_%s" % (leg, channel)] == pytest.approx(v, abs=1e-3)
        assert r["fell"] == 0.0 and math.isnan(r["t_fell_s"])
    else:
        assert "nonfinite" in r.fault_names and r.final_state == "FAULT"
        assert r.injected[0].t_applied_s == pytest.approx(4.5, abs=2e-3)
        assert 0 <= r.injected[0].time_to_safe_ms <= 2.0  # the same cycle, or the next
        with pytest.raises(KeyError, match="no walker measures"):
            r["walking_speed_m_s"]


def test_sil_result_lists_its_measures():
    r = ankle_ctl.run_sil(plant="bench", duration=2)
    assert "peak_torque_nm" in r.measures and "walking_speed_m_s" not in r.measures
    assert r.measures["sim_s"] == pytest.approx(2.0)


@pytest.mark.parametrize("options,cli", [
    ({"duration": 0}, ["--duration", "0"]),
    ({"rate": "fast"}, ["--rate", "fast"]),
    ({"faults": ["angle-nan@99"], "duration": 5}, ["--fault", "angle-nan@99", "--duration", "5"]),
    ({"faults": ["bogus"]}, ["--fault", "bogus"]),
    ({"sensor_noise": 11}, ["--sensor-noise", "11"]),
    ({"init_speed": 0.1}, ["--init-speed", "0.1"]),
])
def test_sil_option_refused_as_ankle_sil_refuses_it(options, cli):
    with pytest.raises(ankle_ctl.AnkleError) as e:
        ankle_ctl.run_sil(**options)
    err = ankle_sil(*cli).stderr.splitlines()[0]
    assert err == "ankle-sil: " + str(e.value)


def test_sil_noise_and_starting_speed_as_ankle_sil():
    """The walker's perturbations reach the run and match ankle-sil's."""
    r = ankle_ctl.run_sil(plant="walker", duration=4, sensor_noise=1, init_speed=1.1, seed=3)
    cli = json.loads(ankle_sil("--plant", "walker", "--duration", "4", "--sensor-noise", "1",
                               "--init-speed", "1.1", "--seed", "3", "--json").stdout)
    exact = ankle_ctl.run_sil(plant="walker", duration=4)
    key = "metabolic_cost_j_per_kg_m"
    assert r[key] == pytest.approx(cli[key], abs=1e-4)
    assert r[key] != pytest.approx(exact[key], abs=1e-4)


def test_sil_unknown_option_and_missing_profile(tmp_path):
    with pytest.raises(ankle_ctl.ArgumentError, match="unknown option 'json'"):
        ankle_ctl.run_sil(json="1")
    with pytest.raises(ankle_ctl.ArgumentError, match="unknown option 'frob'"):
        ankle_ctl.run_sil(frob=1)
    with pytest.raises(ankle_ctl.SilError, match=re.escape(str(tmp_path / "none.yaml"))):
        ankle_ctl.run_sil(plant="bench", profile=str(tmp_path / "none.yaml"))
