#!/usr/bin/env python3
"""Prints mwdctl fit's JSON for the paper's data beside the paper's printed Tables 2 and 3."""
import csv
import json
import sys


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def main():
    fit = json.load(open(sys.argv[1]))
    data = sys.argv[2]
    table2 = read_csv(f"{data}/paper_table2.csv")
    table3 = {int(r["experiment"]): r for r in read_csv(f"{data}/paper_table3.csv")}
    names = ["a0", "a1", "b1", "a2", "b2", "a3", "b3"]
    for g in fit["groups"]:
        e = g["experiment"]
        print(f"\nExperiment {e}: azimuth {g['reference_azimuth_deg']:g} deg, inclination 90 deg, "
              f"{'with' if e == 2 else 'without'} an added magnetic field")
        print("  limb  alpha'  delta |  delta(phi)        alpha''           delta'")
        print("                      |  mwdd    paper     mwdd    paper     mwdd    paper")
        printed = {int(float(r["limb_deg"])): r for r in table2 if int(r["experiment"]) == e}
        for row in g["rows"]:
            p = printed[round(row["angle_deg"])]
            print(f"  {row['angle_deg']:4.0f} {row['alpha_raw_deg']:6.1f} {row['delta_deg']:6.1f} |"
                  f" {row['delta_fit_deg']:7.3f} {float(p['delta_fit_deg']):7.3f}"
                  f"  {row['alpha_corr_deg']:7.3f} {float(p['alpha_corr_deg']):7.3f}"
                  f"  {row['delta_after_deg']:7.3f} {float(p['delta_after_deg']):7.3f}")
        print("  coefficient   mwdd (least squares)   paper (printed)")
        for n in names:
            coeff = round(g['coefficients'][n], 5) + 0.0  # no '-0.00000'
            print(f"  {n:>11} {coeff:14.5f} {float(table3[e][n]):17.3f}")
        print(f"  error before correction: max {g['before']['max_abs_deg']:.3f} deg, rms {g['before']['rms_deg']:.3f} deg")
        print(f"  error after correction:  max {g['after']['max_abs_deg']:.3f} deg, rms {g['after']['rms_deg']:.3f} deg")
    print("\nThe printed a0 values (-1.385, 6.385) are not the least-squares ones: they shift the curve by a")
    print("constant 0.026 and 0.266 deg. Experiment 2's printed a2 = 1.2 and b3 = -0.083 are misprints; the")
    print("paper's own Table 2 was computed with 1.0 and 0. See README.md, 'How the method works'.")


if __name__ == "__main__":
    main()
