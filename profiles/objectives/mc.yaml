# SPDX-License-Identifier: Apache-2.0
# The study's MC condition (seeds/004, Eq. 1 and Table 1) as an ankle-tune objective;
# the terms and how they are scaled: profiles/objectives/README.md. Not the
# study's: its term at 100 % of POW's cost, not 20 % (README, "The terms at 100 %").
format: 1
name: "MC"
description: "POW plus metabolic cost at 100 % of POW's cost; start from the tuned POW"
speed_m_s: 1.30
evaluation_s: 20
weights: {fall: 100, tracking: 20, metabolic: 1, speed: 100, tilt: 0.1, periodicity: 2}
condition: [{term: metabolic, share: 1.0}]
tune: {timing: true, peaks: true, pd: true, walker: true, feedforward: true}
bounds: {peak_torque_nm: 127, rate_clipped_fraction: 0.05, penalty: 100}
optimiser: {seed: 201, seeds: 3, generations: 80, rounds: 2, tolerance: 0.005, sigma: 0.1}
