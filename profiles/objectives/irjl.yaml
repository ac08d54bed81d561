# SPDX-License-Identifier: Apache-2.0
# The study's IRJL condition (seeds/004, Eq. 1 and Table 1) as an ankle-tune objective;
# the terms and how they are scaled: profiles/objectives/README.md. Not the
# study's: its two terms at 50 % of POW's cost each, not 10 % (README, "The terms at 100 %").
format: 1
name: "IRJL"
description: "POW plus both knees' contact force peaks, 50 % of POW's cost each; start from the tuned POW"
speed_m_s: 1.30
evaluation_s: 20
weights: {fall: 100, tracking: 20, metabolic: 1, speed: 100, tilt: 0.1, periodicity: 2}
condition: [{term: knee_intact, share: 0.5}, {term: knee_residual, share: 0.5}]
tune: {timing: true, peaks: true, pd: true, walker: true, feedforward: true}
bounds: {peak_torque_nm: 127, rate_clipped_fraction: 0.05, penalty: 100}
optimiser: {seed: 501, seeds: 3, generations: 80, rounds: 2, tolerance: 0.005, sigma: 0.1}
