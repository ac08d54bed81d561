/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The end of an ankle-tune run: the tuned profile checked and drawn, and the
 * base and the tuned point run side by side, by the sibling programs (found
 * beside ankle-tune, so their formats are the ones every other run has):
 *   ankle-profile check DIR/profile.yaml
 *   ankle-profile plot BASE DIR/profile.yaml -o DIR/torque.svg
 *   ankle-sil --plant walker ... --duration CHECK --out DIR/before --json > DIR/before.json
 *   ankle-sil ... DIR/profile.yaml, DIR/walker.yaml       --out DIR/after  > DIR/after.json
 *   ankle-report DIR/before DIR/after -o DIR/report.svg --html DIR/report.html
 *   ankle-sil ... --push-off-scale F for the base and the tuned pair, F in
 *     0.8, 0.9, 1.1, 1.2 -> DIR/robustness.csv (pair, scale, walked | fell |
 *     fault, or without a run: refused, a scaled profile the device would
 *     not load, or no-push-off, a profile with no push-off pattern)
 * Each command is printed. A run that falls is reported (ankle-sil's exit
 * status 4) and is not an error here.
 */
#ifndef TOOLS_ANKLE_TUNE_REPORT_H
#define TOOLS_ANKLE_TUNE_REPORT_H

/* 0 when every step ran, else -1 (after the remaining steps). */
int tune_report(const char *dir, const char *base_profile, const char *base_walker, double check_s);

#endif
