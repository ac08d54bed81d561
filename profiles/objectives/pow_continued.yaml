# SPDX-License-Identifier: Apache-2.0
# The control for the study's variants: POW's own terms and weights in its
# nominal case, run from the tuned POW with the variants' search (start, sigma,
# seeds, generations, rounds, one case, feed-forward excitations): a variant's
# objective without its condition term. A variant's change is its own only
# where it is beyond what this run finds (tools/tune-study.sh compares the two).
format: 1
name: "POW continued"
description: "POW's terms from the tuned POW, with the variants' search: the control every variant is compared with"
speed_m_s: 1.30
evaluation_s: 20
weights: {fall: 100, tracking: 20, metabolic: 1, speed: 100, tilt: 0.1, periodicity: 2}
tune: {timing: true, peaks: true, pd: true, walker: true, feedforward: true}
bounds: {peak_torque_nm: 127, rate_clipped_fraction: 0.05, penalty: 100}
optimiser: {seed: 701, seeds: 3, generations: 80, rounds: 2, tolerance: 0.005, sigma: 0.1}
