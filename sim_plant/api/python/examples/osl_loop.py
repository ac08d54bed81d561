#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""The compiled controller inside a fixed-rate Python loop, the way an Open
Source Leg script drives a compiled controller: each cycle read the
sensors, call step, command the torque. The sensors and the motor here are
a trivial simulated joint (SimJoint); on a leg they are the actuator's and
the load cell's reads and the actuator's torque command.

    /usr/bin/python3 sim_plant/api/python/examples/osl_loop.py [--profile FILE]
        [--rate HZ] [--duration S] [--fast]

--fast runs on a simulated clock as fast as it can (tests); without it the
loop keeps real time, as on the device. Exit status 0 when the controller
walked without a fault, 1 otherwise.
"""
import argparse
import math
import random
import sys
import time

import ankle_ctl

STRIDE_S = 1.1
STANCE = 0.62  # of the stride


class SimJoint:
    """A foot on a walking leg. In stance the body rolls over the foot: a
    stiff spring, as strong as the foot is loaded, pulls the ankle toward a
    stance angle; in swing the foot hangs free. The motor adds its torque
    (plantarflexion positive)."""

    INERTIA_KG_M2 = 0.2  # foot and the actuator's reflected rotor
    DAMPING_NM_S_PER_RAD = 1.0
    BODY_NM_PER_RAD = 2000.0
    WEIGHT_N = 750.0

    def __init__(self, seed=1):
        self.angle_rad = 0.0
        self.velocity_rad_s = 0.0
        self.t_s = 0.0
        self.torque_nm = 0.0
        self._noise = random.Random(seed)

    def _phase(self):
        return (self.t_s % STRIDE_S) / STRIDE_S

    def _load_fraction(self):
        phase = self._phase()
        return math.sin(math.pi * phase / STANCE) if phase < STANCE else 0.0

    def read(self):
        """Sensors: angle, velocity, axial load (a live load cell is noisy)."""
        load = self.WEIGHT_N * self._load_fraction() + self._noise.gauss(0.0, 1.0)
        return self.angle_rad, self.velocity_rad_s, max(load, 0.0)

    def command_torque(self, torque_nm):
        self.torque_nm = torque_nm

    def advance(self, dt_s, substeps=4):
        h = dt_s / substeps
        for _ in range(substeps):
            loaded = self._load_fraction()
            target = 0.08 * loaded - 0.05
            body = loaded * self.BODY_NM_PER_RAD * (target - self.angle_rad)
            acc = (self.torque_nm + body
                   - self.DAMPING_NM_S_PER_RAD * self.velocity_rad_s) / self.INERTIA_KG_M2
            self.velocity_rad_s += acc * h  # semi-implicit Euler
            self.angle_rad += self.velocity_rad_s * h
            self.t_s += h


def run(profile_path, rate_hz, duration_s, fast):
    """The loop; a summary dict."""
    ctl = ankle_ctl.Controller(ankle_ctl.Profile(profile_path), rate_hz)
    joint = SimJoint()
    ctl.enable()
    dt_s = 1.0 / rate_hz
    start = time.monotonic()
    strikes, peak_nm, walking_from, out = 0, 0.0, None, None
    for k in range(int(round(duration_s * rate_hz))):
        if fast:
            t_s = k * dt_s
        else:  # keep the rate: sleep to the next deadline, step on the real clock
            time.sleep(max(0.0, start + k * dt_s - time.monotonic()))
            t_s = time.monotonic() - start
        angle, velocity, load = joint.read()
        out = ctl.step(t_s, angle, velocity, load)
        joint.command_torque(out.torque_nm)
        joint.advance(dt_s)
        strikes += out.heel_strike
        peak_nm = max(peak_nm, abs(out.torque_nm))
        if out.walking and walking_from is None:
            walking_from = t_s
    return {"heel_strikes": strikes, "peak_nm": peak_nm, "walking_from_s": walking_from,
            "faults": out.fault_names, "state": out.state}


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--profile", default="profiles/pow.yaml")
    ap.add_argument("--rate", type=float, default=500.0, help="loop rate, Hz (500..2000)")
    ap.add_argument("--duration", type=float, default=10.0, help="seconds")
    ap.add_argument("--fast", action="store_true", help="simulated clock, no sleeping")
    a = ap.parse_args(argv)
    try:
        s = run(a.profile, a.rate, a.duration, a.fast)
    except ankle_ctl.AnkleError as e:
        print("osl_loop: %s" % e, file=sys.stderr)
        return 1
    walking = "from %.2f s" % s["walking_from_s"] if s["walking_from_s"] is not None else "never"
    print("osl_loop: %s at %g Hz for %g s: heel strikes %d, walking %s, peak |torque| %.1f N*m"
          % (a.profile, a.rate, a.duration, s["heel_strikes"], walking, s["peak_nm"]))
    print("osl_loop: faults %s; final state %s" % (" ".join(s["faults"]) or "none", s["state"]))
    return 0 if not s["faults"] and s["walking_from_s"] is not None else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
