# SPDX-License-Identifier: Apache-2.0
# POW tuned over the device's push-off variation: every candidate walks with its
# push-off as tuned and scaled by 0.9 and 1.1 (cases; profiles/objectives/README.md).
# Measured on this 2-core VM (2026-12-25, from the shipped POW pair, 906 s with
# make check running beside it): the tuned pair walks 30 s with its push-off
# scaled by 0.8, 0.9, 1.1 and 1.2 (robustness.csv), where the pair of pow.yaml
# falls at 0.8, and 3 of the 4 held-out cases (pow.yaml's: 1); it tracks a
# little less closely (kinematics 7.1 deg, GRF 0.110 BW in the 30 s check,
# against 7.2 and 0.094). Not one of the study's conditions: what to tune for an ankle.
format: 1
name: "POW robust"
description: "POW over push-off scaled 0.9, 1 and 1.1: a pair that walks when the device's push-off varies"
speed_m_s: 1.30
evaluation_s: 20
weights: {fall: 100, tracking: 20, metabolic: 1, speed: 100, tilt: 0.1, periodicity: 2}
tune: {timing: true, peaks: true, pd: true, walker: true}
bounds: {peak_torque_nm: 127, rate_clipped_fraction: 0.05, penalty: 100}
optimiser: {seed: 1, seeds: 3, generations: 20, rounds: 3, tolerance: 0.005, sigma: 0.3}
cases: [{}, {push_off_scale: 0.9}, {push_off_scale: 1.1}]
