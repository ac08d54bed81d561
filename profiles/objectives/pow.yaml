# SPDX-License-Identifier: Apache-2.0
# The study's POW condition (seeds/004, Eq. 1 and Table 1) as an ankle-tune objective;
# the terms and how they are scaled: profiles/objectives/README.md. Not the
# study's: every candidate also walks with its push-off scaled by 0.9 and 1.1
# (cases, for a pair that walks when the device's push-off varies, issue 13's
# robustness), and its cost is the three walks' together (seeds.csv; cases.csv has
# each walk's, the nominal one first); the variants' searches move from it
# (profiles/objectives/README.md, "The shipped chain").
format: 1
name: "POW"
description: "the powered ankle tracking able-bodied gait: patterns, PD law and the patient's control"
speed_m_s: 1.30
evaluation_s: 20
weights: {fall: 100, tracking: 20, metabolic: 1, speed: 100, tilt: 0.1, periodicity: 2}
tune: {timing: true, peaks: true, pd: true, walker: true}
bounds: {peak_torque_nm: 127, rate_clipped_fraction: 0.05, penalty: 100}
optimiser: {seed: 1, seeds: 3, generations: 20, rounds: 3, tolerance: 0.005, sigma: 0.3}
cases: [{}, {push_off_scale: 0.9}, {push_off_scale: 1.1}]
