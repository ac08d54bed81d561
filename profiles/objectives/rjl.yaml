# SPDX-License-Identifier: Apache-2.0
# The study's RJL condition (seeds/004, Eq. 1 and Table 1) as an ankle-tune objective;
# the terms and how they are scaled: profiles/objectives/README.md. Not the
# study's: its term at 100 % of POW's cost, not 20 % (README, "The terms at 100 %").
format: 1
name: "RJL"
description: "POW plus the residual knee's contact force peak at 100 % of POW's cost; start from the tuned POW"
speed_m_s: 1.30
evaluation_s: 20
weights: {fall: 100, tracking: 20, metabolic: 1, speed: 100, tilt: 0.1, periodicity: 2}
condition: [{term: knee_residual, share: 1.0}]
tune: {timing: true, peaks: true, pd: true, walker: true, feedforward: true}
bounds: {peak_torque_nm: 127, rate_clipped_fraction: 0.05, penalty: 100}
optimiser: {seed: 401, seeds: 3, generations: 80, rounds: 2, tolerance: 0.005, sigma: 0.1}
