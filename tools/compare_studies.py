#!/usr/bin/python3
"""Two studies' reproduction tables side by side, row by row: each row's mean ± replica
s.d. in both, their difference, and whether it exceeds the combined scatter
sqrt(s_a^2 + s_b^2) of the two (the trends table's rule for a difference; a stricter
test than the standard error of a difference of means, which is smaller by the square
root of the replica count). Rows are matched on (quantity, sample); a row missing from
either table, or without a value, is left out and counted on stderr.

  tools/compare_studies.py OLD/tables/reproduction.csv NEW/tables/reproduction.csv \\
      --labels "physics 4" "physics 5" [--quantity "q/p at the critical state" ...]
"""
import argparse
import math
import sys
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "workflow" / "scripts"))
from outputs import read_table  # noqa: E402

COLUMNS = ["quantity", "sample", "paper", "ours", "spread", "replicas"]


def read(path):
    """A reproduction.csv (the pipeline's own reader), or an exit naming the file and what is wrong."""
    try:
        return read_table(path, COLUMNS, "reproduction")
    except SystemExit as error:
        sys.exit(f"{error} (not a reproduction table)")


def compare(table_a, table_b, quantities=None):
    """One row per (quantity, sample) with a value in both tables: the values, spreads and
    replica counts of each, the difference b − a, the combined scatter (NaN when either
    spread is unknown) and a verdict: outside, inside or 'no spread'."""
    merged = table_a[COLUMNS].merge(table_b[COLUMNS], on=["quantity", "sample"], suffixes=("_a", "_b"))
    if quantities:
        merged = merged[merged["quantity"].isin(quantities)]
    merged = merged.dropna(subset=["ours_a", "ours_b"]).copy()
    merged["difference"] = merged["ours_b"] - merged["ours_a"]
    merged["scatter"] = [math.hypot(a, b) for a, b in zip(merged["spread_a"], merged["spread_b"])]
    merged["verdict"] = [
        "no spread" if math.isnan(scatter) else ("outside" if abs(difference) > scatter else "inside")
        for difference, scatter in zip(merged["difference"], merged["scatter"])]
    return merged.reset_index(drop=True)


def value_text(value, spread, replicas):
    if math.isnan(spread):
        return f"{value:.4g}"
    return f"{value:.4g} ± {spread:.2g} ({int(replicas)})"


def markdown(rows, labels):
    lines = [f"| quantity | sample | paper | {labels[0]} | {labels[1]} | difference | combined s.d. | |",
             "|---|---|---:|---:|---:|---:|---:|---|"]
    for row in rows.itertuples():
        paper_value = row.paper_a if not pd.isna(row.paper_a) else row.paper_b
        paper = "—" if pd.isna(paper_value) else f"{paper_value:.3g}"
        scatter = "—" if math.isnan(row.scatter) else f"{row.scatter:.2g}"
        lines.append(f"| {row.quantity} | {row.sample} | {paper} | "
                     f"{value_text(row.ours_a, row.spread_a, row.replicas_a)} | "
                     f"{value_text(row.ours_b, row.spread_b, row.replicas_b)} | {row.difference:+.3g} | {scatter} | "
                     f"{row.verdict} |")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("table_a", help="the first study's tables/reproduction.csv")
    parser.add_argument("table_b", help="the second study's tables/reproduction.csv")
    parser.add_argument("--labels", nargs=2, default=["a", "b"], metavar=("A", "B"), help="column titles")
    parser.add_argument("--quantity", action="append", help="keep only this quantity (repeatable)")
    options = parser.parse_args()
    table_a, table_b = read(options.table_a), read(options.table_b)
    rows = compare(table_a, table_b, options.quantity)
    if rows.empty:
        sys.exit("no (quantity, sample) row has a value in both tables")
    left_out = len(table_a) + len(table_b) - 2 * len(rows)
    print(markdown(rows, options.labels))
    print(f"{len(rows)} rows compared, {left_out} rows of the two tables left out (in one only, or without a value, "
          "or not asked for)", file=sys.stderr)


if __name__ == "__main__":
    main()
