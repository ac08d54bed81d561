#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The simulated patient against the study (seeds/004), from a tune study.

Usage: tools/study-compare.py OUT [MORE_OUT...] [--study STUDY_CSV]

OUT holds one folder per condition (pass, pow, mc, ijl, rjl, irjl, dynbal)
with ankle-tune's cases.csv (or seeds.csv, from an ankle-tune before it);
each seed's best point of the last round, in its objective's first case, is
one sample. Prints Markdown: every measure as mean +- SD over the seeds beside
the study's figure (sim_plant/analysis/data/study004_results.csv), then the
checks of issue 13's done-when list, each "holds" or "does not hold" with
its numbers, and of issue 14's (the tuned variants' terms, the peak
torques, the 30 s checks in OUT/C/after.json, the wall time of each run in
OUT/times.txt; "not measured" where a file is missing). A difference
between two conditions is called only where the seeds' ranges do not
overlap; otherwise it is "within the spread". Beside it, a one-sided
permutation test of the difference of the means, the seeds taken as
independent (every split of both conditions' seeds into two groups of
their sizes, or MAX_SPLITS random ones beyond that; with 3 seeds against
3 the smallest p is 1/20, which is the range rule; no correction for the
number of rows). MORE_OUT are replications (OUT2/C: condition C run again
from the same tuned POW with a --seed set apart from every other run's;
nothing checks that they are): their seeds join OUT's in every condition
they have (a seed value in two is refused); the tuned pairs, their 30 s
checks and the times are OUT's. Each
variant is judged against the control (OUT/pow_continued: POW's objective
run from the tuned POW with the variants' search, so the extra generations
alone move it too) when there is one, else against POW.
"""
import argparse
import csv
import itertools
import json
import math
import os
import random
import statistics
import sys

CONDITIONS = ["pass", "pow", "mc", "ijl", "rjl", "irjl", "dynbal"]
CONTROL = "pow_continued"
POWERED = [c for c in CONDITIONS if c != "pass"]
MAX_SPLITS = 200_000  # the permutation test's splits, at most (C(n + m, n)); beyond, as many random
PEAK_TORQUE_NM = (104.0, 127.0)  # the study's peak ankle torques (issue 14)
CHECK_S = 30.0  # every tuned profile walks this long (issue 14)
WALL_LIMIT_S = 15 * 60  # one condition's tuning on this machine (issue 14)
# issue 14: each variant lowers its own term(s), beyond the spread
OWN_TERMS = [("mc", ["metabolic_j_per_kg_m"], "MC's metabolic cost"),
             ("ijl", ["knee_intact_bw"], "IJL's intact knee peak"),
             ("rjl", ["knee_residual_bw"], "RJL's residual knee peak"),
             ("irjl", ["knee_intact_bw", "knee_residual_bw"], "IRJL's intact and residual knee peaks")]
HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_STUDY = os.path.join(HERE, "..", "sim_plant", "analysis", "data", "study004_results.csv")
MEASURES = [  # seeds.csv column, heading, digits
    ("metabolic_j_per_kg_m", "metabolic J/(kg m)", 3),
    ("metabolic_net_j_per_kg_m", "without basal", 3),
    ("metabolic_uchida2016_j_per_kg_m", "Uchida 2016 J/(kg m)", 3),
    ("metabolic_uchida2016_net_j_per_kg_m", "Uchida without basal", 3),
    ("knee_intact_bw", "intact knee BW", 2),
    ("knee_residual_bw", "residual knee BW", 2),
    ("kinematics_deg", "kinematics RMSE deg", 2),
    ("grf_bw", "GRF RMSE BW", 3),
    ("wbam_first_half", "WBAM 1st half", 4),
    ("wbam_second_half", "WBAM 2nd half", 4),
    ("wbam_difference", "WBAM difference", 4),
]
# columns an ankle-tune before 7086e65 did not write: "not measured" without them
LATER_COLUMNS = ("metabolic_uchida2016_j_per_kg_m", "metabolic_uchida2016_net_j_per_kg_m")
STUDY_OF = {  # measure -> the study file's column
    "kinematics_deg": "kinematics_rmse_deg",
    "grf_bw": "grf_rmse_bw",
    "wbam_first_half": "wbam_first_half",
    "wbam_second_half": "wbam_second_half",
    "wbam_difference": "wbam_difference",
}
# (variant, measure, the study's direction versus POW: -1 lower, +1 higher)
DIRECTIONS = [
    ("mc", "metabolic_j_per_kg_m", -1),
    ("ijl", "metabolic_j_per_kg_m", -1),
    ("rjl", "metabolic_j_per_kg_m", -1),
    ("irjl", "metabolic_j_per_kg_m", +1),
    ("dynbal", "metabolic_j_per_kg_m", +1),
    ("ijl", "knee_intact_bw", -1),
    ("rjl", "knee_residual_bw", -1),
    ("irjl", "knee_intact_bw", -1),
    ("irjl", "knee_residual_bw", -1),
    ("dynbal", "wbam_difference", -1),
]


def read_seeds(out, cond):
    """The seeds' bests and the run's best ("best") in seeds.csv's columns, each
    in its objective's first case: the pair's first row in cases.csv (POW's
    nominal case: its measures, whether it walked, its peak torque; seeds.csv
    has them over all its push-off cases), or seeds.csv itself for a run
    without cases.csv (an ankle-tune before it)."""
    path = os.path.join(out, cond, "cases.csv")
    if not os.path.exists(path):
        path = os.path.join(out, cond, "seeds.csv")
        with open(path, newline="") as f:
            return path, list(csv.DictReader(f))
    rows, seen = [], set()
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            pair = r.pop("pair")
            if pair == "base" or pair in seen:
                continue
            seen.add(pair)
            for col in ("init_speed_m_s", "push_off_scale", "outcome"):
                del r[col]
            rows.append({"seed": pair, **r})
    return path, rows


def tuned_peak_nm(out, cond):
    """The tuned pair's peak torque (the best row, which must have walked)."""
    path, rows = read_seeds(out, cond)
    best = [r for r in rows if r["seed"] == "best" and r["walked"] == "1"]
    if not best:
        raise SystemExit(f"study-compare: {path}: no best row that walked")
    return float(best[0]["peak_torque_nm"])


def seed_rows(out, cond):
    """{seed: its row as floats} of the last round's seeds that walked."""
    path, rows = read_seeds(out, cond)
    rows = [r for r in rows if r["seed"] != "best" and r["walked"] == "1"]
    if not rows:
        raise SystemExit(f"study-compare: {path}: no seed walked")
    missing = [col for col, _, _ in MEASURES if col not in rows[0] and col not in LATER_COLUMNS]
    if missing:
        raise SystemExit(f"study-compare: {path}: no column {', '.join(missing)} "
                         "(written by an older ankle-tune)")
    later = {col: math.nan for col in LATER_COLUMNS}
    return {r["seed"]: {**later, **{k: float(v) for k, v in r.items() if k != "seed"}} for r in rows}


def seeds(outs, cond):
    """The seeds of cond in the first OUT and in every other that has it, as dicts of floats."""
    pooled = seed_rows(outs[0], cond)
    for out in outs[1:]:
        if not os.path.isdir(os.path.join(out, cond)):
            continue
        more = seed_rows(out, cond)
        twice = sorted(set(pooled) & set(more))
        if twice:
            raise SystemExit(f"study-compare: {out}/{cond}: seed {twice[0]} is in an earlier OUT too "
                             "(a replication needs first seeds of its own)")
        pooled.update(more)
    return list(pooled.values())


def check_replications(outs):
    """Every OUT after the first a folder with at least one condition's."""
    for out in outs[1:]:
        if not any(os.path.isdir(os.path.join(out, c)) for c in CONDITIONS + [CONTROL]):
            raise SystemExit(f"study-compare: {out}: not a folder of conditions (pow, mc, ..., "
                             f"{CONTROL}) to take more seeds from")


def values(rows, measure):
    return [r[measure] for r in rows]


def mean_sd(xs):
    return statistics.fmean(xs), (statistics.stdev(xs) if len(xs) > 1 else 0.0)


def fmt(xs, digits):
    if any(math.isnan(x) for x in xs):
        return "not measured"
    m, s = mean_sd(xs)
    return f"{m:.{digits}f} +- {s:.{digits}f}"


def permutation_p(a, b, side):
    """The one-sided p of mean(a) - mean(b) being this far below (side -1) or
    above (+1) zero, the seeds taken as independent: the share of the splits
    of a + b into groups of their sizes whose difference is at least as far
    (ties count). Every split up to MAX_SPLITS, else MAX_SPLITS random ones
    (a fixed stream) and (hits + 1) / (splits + 1). (p, sampled)."""
    pooled, n = a + b, len(a)
    # the difference of the means grows with the group's sum: compare sums
    seen, slack = math.fsum(a), 1e-9 * math.fsum(abs(x) for x in pooled)
    def farther(group):
        return side * (math.fsum(group) - seen) >= -slack
    if math.comb(len(pooled), n) <= MAX_SPLITS:
        hits = [farther(g) for g in itertools.combinations(pooled, n)]
        return sum(hits) / len(hits), False
    rng = random.Random(0)
    hits = sum(farther(rng.sample(pooled, n)) for _ in range(MAX_SPLITS))
    return (hits + 1) / (MAX_SPLITS + 1), True


def p_text(a, b, side):
    p, sampled = permutation_p(a, b, side)
    return f"{p:.3f}" + (f" (of {MAX_SPLITS} random splits)" if sampled else "")


def direction(a, b):
    """-1 when every a is below every b, +1 when above, 0 when the ranges overlap."""
    if max(a) < min(b):
        return -1
    if min(a) > max(b):
        return +1
    return 0


def study_rows(path):
    with open(path, newline="") as f:
        return {r["condition"].lower(): r for r in csv.DictReader(f)}


def measures_table(data, study):
    pow_met = statistics.fmean(values(data["pow"], "metabolic_j_per_kg_m"))
    head = ["condition", "n"]
    for col, name, _ in MEASURES:
        head.append(name)
        if col == "metabolic_j_per_kg_m":
            head += ["vs POW %", "study vs POW %"]
        if col in STUDY_OF:
            head.append("study")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for c in CONDITIONS:
        rows = data[c]
        cells = [c.upper(), str(len(rows))]
        for col, _, digits in MEASURES:
            cells.append(fmt(values(rows, col), digits))
            if col == "metabolic_j_per_kg_m":
                rel = 100.0 * (statistics.fmean(values(rows, col)) / pow_met - 1.0)
                cells += [f"{rel:+.1f}", f"{float(study[c]['metabolic_vs_pow_pct']):+.1f}"]
            if col in STUDY_OF:
                cells.append(study[c][STUDY_OF[col]])
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def check(name, ok, numbers):
    """ok: True, False, or None (not measured)."""
    word = "not measured" if ok is None else ("holds" if ok else "does not hold")
    return f"| {name} | {word} | {numbers} |"


def span(xs, digits):
    return f"{min(xs):.{digits}f}..{max(xs):.{digits}f}"


def checks_table(data, study):
    m = {c: {col: statistics.fmean(values(data[c], col)) for col, _, _ in MEASURES} for c in data}
    lines = ["| issue 13 asks | result | measured |", "|---|---|---|"]
    for col, need, label in [("metabolic_j_per_kg_m", 12.0, "basal included"),
                             ("metabolic_net_j_per_kg_m", 15.0, "without basal"),
                             ("metabolic_uchida2016_j_per_kg_m", 12.0, "Uchida 2016, basal included"),
                             ("metabolic_uchida2016_net_j_per_kg_m", 15.0, "Uchida 2016, without basal")]:
        below = 100.0 * (1.0 - m["pow"][col] / m["pass"][col])
        name = f"POW's metabolic cost at least {need:.0f} % below PASS ({label})"
        lines.append(check(name, None, "not measured (a seeds.csv without the column)")
                     if math.isnan(below) else check(name, below >= need, f"{below:.1f} % below"))
    gap = m["pass"]["knee_intact_bw"] - m["pow"]["knee_intact_bw"]
    lines.append(check("PASS's intact knee peak at least 1.0 BW above POW's", gap >= 1.0,
                       f"{gap:+.2f} BW"))
    lines.append(check("POW's kinematics RMSE under 5 deg", m["pow"]["kinematics_deg"] < 5.0,
                       f"{m['pow']['kinematics_deg']:.2f} deg"))
    lines.append(check("POW's GRF RMSE under 0.10 BW", m["pow"]["grf_bw"] < 0.10,
                       f"{m['pow']['grf_bw']:.3f} BW"))
    worst, where = 1.0, ""
    for c in CONDITIONS:
        for col in ("wbam_first_half", "wbam_second_half"):
            ratio = m[c][col] / float(study[c][col])
            off = max(ratio, 1.0 / ratio) if ratio > 0 else float("inf")
            if off > worst:
                worst, where = off, f"{c.upper()} {col.replace('wbam_', '').replace('_', ' ')}"
    lines.append(check("WBAM ranges within 1.5x the study's", worst <= 1.5,
                       f"worst {worst:.2f}x ({where})" if where else "all within"))
    return lines


def against(data, cond, reference, col):
    """'A..B against C..D (POW's E..F)': a variant's seeds, the reference's, POW's."""
    text = f"{span(values(data[cond], col), 3)} against {span(values(data[reference], col), 3)}"
    if reference != "pow":
        text += f" (POW's {span(values(data['pow'], col), 3)})"
    return text


def own_terms_rows(data, reference):
    """Issue 14's variant rows: each one's own terms against the reference's seeds."""
    name = "the control's" if reference == CONTROL else "POW's"
    for c, cols, label in OWN_TERMS:
        ok = all(direction(values(data[c], col), values(data[reference], col)) == -1 for col in cols)
        numbers = "; ".join(against(data, c, reference, col) + ", p "
                            + p_text(values(data[c], col), values(data[reference], col), -1)
                            for col in cols)
        yield check(f"{label} below {name}, beyond the spread", ok, numbers)
    others = [c for c in CONDITIONS if c != "dynbal"]
    lowest = min(others, key=lambda c: min(values(data[c], "wbam_difference")))
    dyn = values(data["dynbal"], "wbam_difference")
    ok = all(max(dyn) < min(values(data[c], "wbam_difference")) for c in others)
    yield check("DynBal's WBAM range difference the smallest of the seven conditions, beyond the spread",
                ok, f"{span(dyn, 4)} against the lowest of the others, {lowest.upper()}'s "
                f"{span(values(data[lowest], 'wbam_difference'), 4)}")


def after_checks(out):
    """{condition: its 30 s check (after.json)} for those that have one."""
    runs = {}
    for c in CONDITIONS:
        path = os.path.join(out, c, "after.json")
        if os.path.exists(path):
            with open(path) as f:
                runs[c] = json.load(f)
    return runs


def wall_times(out):
    """{run: its longest wall time, s} from OUT/times.txt, or None without one."""
    path = os.path.join(out, "times.txt")
    if not os.path.exists(path):
        return None
    times = {}
    with open(path) as f:
        for n, line in enumerate(f, 1):
            fields = line.split()
            if not fields:
                continue
            try:
                name, seconds = fields[0], float(fields[1])
                if len(fields) != 2:
                    raise ValueError
            except (ValueError, IndexError):
                raise SystemExit(f"study-compare: {path}:{n}: not 'CONDITION SECONDS': {line.strip()}")
            times[name] = max(seconds, times.get(name, 0.0))
    return times


def peaks_row(out):
    lo, hi = PEAK_TORQUE_NM
    peaks = {c: tuned_peak_nm(out, c) for c in POWERED}
    outside = [f"{c.upper()} {v:.1f}" for c, v in peaks.items() if not lo <= v <= hi]
    return check(f"the powered conditions' tuned peak torques (mean per-stride peak) within "
                 f"{lo:.0f}..{hi:.0f} N*m", not outside,
                 f"{min(peaks.values()):.1f}..{max(peaks.values()):.1f} N*m"
                 + (f" ({', '.join(outside)} outside)" if outside else ""))


def walks_row(out):
    name = f"every tuned profile walks {CHECK_S:.0f} s"
    runs = after_checks(out)
    if not runs:
        return check(name, None, "no after.json (--no-report)")
    missing = [c.upper() for c in CONDITIONS if c not in runs]
    if missing:
        return check(name, None, f"no after.json for {', '.join(missing)}")
    bad = [f"{c.upper()} {r.get('outcome')} after {r.get('sim_s', 0):.0f} s" for c, r in runs.items()
           if r.get("outcome") != "walked" or r.get("sim_s", 0) < CHECK_S]
    return check(name, not bad, ", ".join(bad) if bad else f"{len(runs)} of {len(runs)}")


def wall_row(out, reference):
    runs = CONDITIONS + ([CONTROL] if reference == CONTROL else [])
    name = f"each tuning run ({len(runs)}) under {WALL_LIMIT_S / 60:.0f} minutes"
    times = wall_times(out)
    if times is None:
        return check(name, None, "no times.txt")
    missing = [c.upper() for c in runs if c not in times]
    if missing:
        return check(name, None, f"no time for {', '.join(missing)}")
    slowest = max(times, key=times.get)
    return check(name, times[slowest] < WALL_LIMIT_S, f"the longest {slowest.upper()} {times[slowest]:.0f} s")


def tuning_table(data, reference, out, pooled):
    lines = ["| issue 14 asks | result | measured |", "|---|---|---|"]
    lines += own_terms_rows(data, reference)
    runs = [peaks_row(out), walks_row(out), wall_row(out, reference)]
    if pooled:  # the tuned pairs, their checks and times are OUT's alone
        runs = [r.replace("| ", f"| {out}'s runs: ", 1) for r in runs]
    return lines + runs


def directions_table(data, reference):
    name = "the control" if reference == CONTROL else "POW (no control run)"
    lines = [f"| variant | measure | study vs POW | here vs {name} (seeds' ranges) | matching | "
             "p, the study's direction |", "|---|---|---|---|---|---|"]
    for c, col, want in DIRECTIONS:
        a, b = values(data[c], col), values(data[reference], col)
        got = direction(a, b)
        word = {-1: "lower", 1: "higher", 0: "within the spread"}
        match = "yes" if got == want else ("not called" if got == 0 else "no")
        lines.append(f"| {c.upper()} | {col} | {word[want]} | {word[got]} | {match} | "
                     f"{p_text(a, b, want)} |")
    return lines


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="study-compare.py", description=__doc__.strip().splitlines()[0])
    ap.add_argument("outs", nargs="+", metavar="OUT", help="a tune study's folder, then replications")
    ap.add_argument("--study", default=DEFAULT_STUDY, metavar="STUDY_CSV",
                    help="the study's figures (default: %(default)s)")
    return ap.parse_args(argv[1:])


def main(argv):
    args = parse_args(argv)
    outs, out = args.outs, args.outs[0]
    study = study_rows(args.study)
    check_replications(outs)
    data = {c: seeds(outs, c) for c in CONDITIONS}
    reference = "pow"
    if any(os.path.exists(os.path.join(out, CONTROL, f)) for f in ("cases.csv", "seeds.csv")):
        data[CONTROL] = seeds(outs, CONTROL)
        reference = CONTROL
    read = ", ".join(f"{c} {os.path.basename(read_seeds(out, c)[0])}" for c in data)
    if len(outs) > 1:
        read += f"; seeds also from {', '.join(outs[1:])}"
    print("The patient against the study: mean +- SD over each condition's seeds "
          "(each seed's best of the last round, in its objective's first case; n seeds "
          f"walked), beside seeds/004. Read from: {read}.\n")
    print("\n".join(measures_table(data, study)))
    print("\nIssue 13's done-when list on these numbers:\n")
    print("\n".join(checks_table(data, study)))
    print("\nThe direction of each variant's change (called only where the seeds' ranges "
          "do not overlap):\n")
    print("\n".join(directions_table(data, reference)))
    print("\nIssue 14's done-when list on these numbers (the variants against "
          + ("the control" if reference == CONTROL else "POW, no control run") + "):\n")
    print("\n".join(tuning_table(data, reference, out, len(outs) > 1)))


if __name__ == "__main__":
    main(sys.argv)
