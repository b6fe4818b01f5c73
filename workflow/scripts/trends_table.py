"""The paper's trends, checked on our numbers: each qualitative claim Azema, Radjai &
Saussine (2009) make when they compare polyhedra (S1) with spheres (S2), or the
contact classes of S1, written as one inequality on the reproduction table's values,
with its verdict.

Input: the reproduction table (reproduction.csv): per row its value `ours` (the mean
over a sample's replicas), `spread` (their sample standard deviation, empty for one
replica) and `replicas`. A trend whose values are not all in it (a sample not run, a
column missing) is 'cannot tell', with the reason. Verdicts:
  holds          the inequality is true of our values, by more than their scatter
  does not hold  it is false, by more than their scatter
  not resolved   true or false by less than the scatter: the replicas cannot tell
  cannot tell    a value it needs is missing
The bounds that the inequalities use for the paper's "comparable", "much less" and
"about" are written in each trend's test; they are ours, stated, not the paper's.

Margin and scatter. Each trend's test is one inequality, or a conjunction of them
(two bounds of an interval; "f_s/f_t > 1 and f_s/f_d > 1"), each written as a margin
m(values) that is positive where it holds: the difference that decides it, such as
q/p(S1) - q/p(S2), a_n(S2)/2 - a_t(S2), or for a ratio or one value within bounds,
its distance from each bound (ratio - 2/3, 3/2 - ratio). The scatter of a margin is
its standard deviation when each value it uses varies as one replica does,
  scatter = sqrt(sum_i (dm/dv_i)^2 s_i^2),   s_i the `spread` of value v_i,
propagated to first order (exact for the differences and sums, which are linear; for
a ratio r = f/b it is |r| sqrt((s_f/f)^2 + (s_b/b)^2)); for the difference of two
values it is sqrt(s_1^2 + s_2^2). The values are taken as independent: the table
gives no covariances, though the values of one sample come from the same packings.
An inequality is resolved when |margin| > scatter; a trend holds when each of its
inequalities is resolved true, does not hold when one is resolved false, and is not
resolved otherwise. The `scatter` column gives each margin against its scatter.

Why the scatter of single replicas and not the standard error of the means
(sqrt(s_1^2/n_1 + s_2^2/n_2)): the paper's claims are about a packing of polyhedra
against a packing of spheres, so a trend we publish should hold beyond the
packing-to-packing scatter that anyone rerunning one packing meets; and with the two
or three replicas we can afford, s_i is itself uncertain by about half its value, so
one standard error of the means would call a difference resolved by chance too often.
The criterion is therefore the stricter one, and it does not shrink with more
replicas: more replicas make s_i a better estimate, not smaller.

Scatter unknown. Where a value the trend needs has no spread (one replica; on the
table's ratio rows, a(S2)/a(S1), one replica of either sample), the trend is decided
on the values alone, holds or does not hold as before replicas, and its `scatter`
column says the scatter is unknown and why: such a verdict is not a resolved one."""
import argparse
import csv
import io
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from outputs import csv_comment, provenance_of_csv, read_table, run, write_text  # noqa: E402
from reproduction_table import ROWS  # noqa: E402

QUANTITY = {key: quantity for key, quantity, *_ in ROWS}
VERDICTS = ("holds", "does not hold", "not resolved", "cannot tell")


def ratio(top, bottom):
    return top / bottom if bottom else math.nan


def s1_against_s2(claim, where, key, label, s1_larger=True, unit=""):
    """A trend that one quantity is larger (or smaller) for polyhedra than for spheres."""
    sign = ">" if s1_larger else "<"
    return (claim, where, f"{label}(S1) {sign} {label}(S2)", [(key, "S1"), (key, "S2")],
            (lambda s1, s2: [s1 - s2]) if s1_larger else (lambda s1, s2: [s2 - s1]),
            lambda s1, s2: f"{s1:.3g} vs {s2:.3g}{unit}")


def one_value(claim, where, test, need, margins, shown="{:.3g}"):
    """A trend on one value of the table."""
    return (claim, where, test, [need], margins, lambda value: shown.format(value))


def within(value, low, high):
    """The margins of low < value < high: its distance from each bound."""
    return [value - low, high - value]


# (claim, where the paper says it, test as text, the values it needs as (key, sample),
#  the test's margins as a function of those values (each > 0 where it holds), the number to show)
TRENDS = [
    ("polyhedra are stronger: critical q/p of S1 above S2's (paper: about twice)", "§3, Fig. 4",
     "q/p(S1) > q/p(S2)", [("q_over_p", "S1"), ("q_over_p", "S2")],
     lambda s1, s2: [s1 - s2], lambda s1, s2: f"ratio {ratio(s1, s2):.3g}"),
    s1_against_s2("polyhedra have the larger critical friction angle phi0 (34 against 18 deg)", "§3",
                  "phi0", "phi0", unit=" deg"),
    s1_against_s2("polyhedra dilate more at the peak (psi 5 against 2.5 deg)", "§3, Fig. 5",
                  "psi_peak", "psi_peak", unit=" deg"),
    s1_against_s2("polyhedra have more contacts per particle (z 5.5 against 4)", "§4, Fig. 7", "z", "z"),
    ("in S1 the force anisotropy dominates the fabric anisotropy (0.88 against 0.2)", "§5, Fig. 12",
     "(a_n + a_t)(S1) > (a + a_l)(S1)", [("force_anisotropy", "S1"), ("fabric_anisotropy", "S1")],
     lambda force, fabric: [force - fabric], lambda force, fabric: f"{force:.3g} vs {fabric:.3g}"),
    ("in S2 force and fabric anisotropies are comparable (0.26 and 0.24)", "§5, Fig. 12",
     "2/3 < (a_n + a_t)/(a + a_l) < 3/2 in S2", [("force_anisotropy", "S2"), ("fabric_anisotropy", "S2")],
     lambda force, fabric: within(ratio(force, fabric), 2 / 3, 1.5),
     lambda force, fabric: f"ratio {ratio(force, fabric):.3g}"),
    s1_against_s2("the force anisotropy is larger for polyhedra", "§5, Fig. 12", "force_anisotropy",
                  "(a_n + a_t)"),
    one_value("the contact (fabric) anisotropy a is larger for spheres (by a factor 3)", "§4, Fig. 12",
              "a(S2)/a(S1) > 1", ("a_ratio", "S2/S1"), lambda r: [r - 1], "ratio {:.3g}"),
    ("in S2 the tangential force anisotropy is much less than the normal one (0.05 against 0.21)", "§5",
     "a_t(S2) < a_n(S2)/2", [("a_t", "S2"), ("a_n", "S2")],
     lambda a_t, a_n: [a_n / 2 - a_t], lambda a_t, a_n: f"{a_t:.3g} vs {a_n:.3g}"),
    one_value("q/p agrees with (2/5)(a + a_l + a_n + a_t) in S1", "§5, Fig. 13",
              "|q/p over the sum - 1| < 0.1 in S1", ("sff_ratio", "S1"), lambda r: within(r, 0.9, 1.1),
              "ratio {:.3g}"),
    one_value("q/p agrees with (2/5)(a + a_l + a_n + a_t) in S2", "§5, Fig. 13",
              "|q/p over the sum - 1| < 0.1 in S2", ("sff_ratio", "S2"), lambda r: within(r, 0.9, 1.1),
              "ratio {:.3g}"),
    s1_against_s2("strong forces fall off more slowly for polyhedra (beta 0.9 against 1.1)", "§6, Fig. 15",
                  "beta", "beta", s1_larger=False),
    s1_against_s2("weak forces are more numerous at low force for polyhedra (alpha -0.24 against 0.05)",
                  "§6, Fig. 15", "alpha", "alpha", s1_larger=False),
    one_value("about 60 % of the forces are weak, in S1", "§6", "|weak fraction - 0.6| < 0.05 in S1",
              ("weak_fraction", "S1"), lambda w: within(w, 0.55, 0.65)),
    one_value("about 60 % of the forces are weak, in S2", "§6", "|weak fraction - 0.6| < 0.05 in S2",
              ("weak_fraction", "S2"), lambda w: within(w, 0.55, 0.65)),
    ("simple contacts are the majority in S1 (k_s 0.7)", "§7, Fig. 17",
     "k_s > k_d + k_t in S1", [("k_s", "S1"), ("k_d", "S1"), ("k_t", "S1")],
     lambda k_s, k_d, k_t: [k_s - k_d - k_t], lambda k_s, k_d, k_t: f"{k_s:.3g} vs {k_d + k_t:.3g}"),
    one_value("double and triple contacts carry most of the shear stress", "§7, Fig. 16",
              "(q_d + q_t)/q_s > 1 in S1", ("q_dt_over_q_s", "S1"), lambda r: [r - 1], "ratio {:.3g}"),
    ("simple contacts carry the largest mean force (f_s twice f_t, 2.3 times f_d)", "§7, Fig. 17",
     "f_s/f_t > 1 and f_s/f_d > 1 in S1", [("f_s_over_f_t", "S1"), ("f_s_over_f_d", "S1")],
     lambda over_t, over_d: [over_t - 1, over_d - 1],
     lambda over_t, over_d: f"f_s/f_t {over_t:.3g}, f_s/f_d {over_d:.3g}"),
]


def margin_scatters(margins, found, spreads):
    """The standard deviation of each margin when value i varies with s.d. spreads[i],
    independently: first-order propagation, the derivatives by central differences
    (exact, to rounding, for the linear margins)."""
    variances = [0.0] * len(margins(*found))
    for index, (value, spread) in enumerate(zip(found, spreads)):
        if not spread:
            continue
        step = 1e-6 * max(abs(value), 1.0)
        up, down = list(found), list(found)
        up[index] += step
        down[index] -= step
        for which, (high, low) in enumerate(zip(margins(*up), margins(*down))):
            variances[which] += ((high - low) / (2 * step) * spread) ** 2
    return [math.sqrt(variance) for variance in variances]


def unknown_scatter(needs, measured):
    """Why a trend's scatter is unknown: its values that carry no spread."""
    single, other = [], []
    for key, sample in needs:
        _, spread, replicas = measured[(key, sample)]
        if spread is not None:
            continue
        if replicas <= 1:  # a ratio row A/B: A or B of one replica
            single += [sample] if sample not in single else []
        else:
            other.append(f"{QUANTITY[key]} ({sample})")
    reasons = (["one replica of " + ", ".join(single)] if single else []) + \
        (["no spread in the reproduction table for " + "; ".join(other)] if other else [])
    return "unknown: " + "; ".join(reasons)


def decide(margins, scatters):
    """The verdict of a conjunction of inequalities from their margins and scatters."""
    if any(not math.isfinite(margin) or margin < -scatter for margin, scatter in zip(margins, scatters)):
        return "does not hold"
    if all(margin > scatter for margin, scatter in zip(margins, scatters)):
        return "holds"
    return "not resolved"


def verdicts(measured):
    """measured: {(key, sample): (value, spread, replicas)}, value and spread float or
    None -> one dict per trend."""
    rows = []
    for claim, where, test, needs, margins, shown in TRENDS:
        entries = [measured.get(need, (None, None, 0)) for need in needs]
        found = [entry[0] for entry in entries]
        absent = [f"{QUANTITY[key]} ({sample})" for (key, sample), value in zip(needs, found) if value is None]
        if absent:
            rows.append(dict(trend=claim, paper=where, test=test, ours="", verdict="cannot tell", scatter="",
                             note="not in the reproduction table: " + "; ".join(absent)))
            continue
        spreads = [entry[1] for entry in entries]
        values = margins(*found)
        if None in spreads:
            verdict = "holds" if all(value > 0 for value in values) else "does not hold"
            scatter = unknown_scatter(needs, measured)
        else:
            scatters = margin_scatters(margins, found, spreads)
            verdict = decide(values, scatters)
            scatter = "; ".join(f"margin {value:+.3g} against scatter {spread:.3g}"
                                for value, spread in zip(values, scatters))
        rows.append(dict(trend=claim, paper=where, test=test, ours=shown(*found), verdict=verdict,
                         scatter=scatter, note=""))
    return rows


def number_or_none(cell, path, quantity, sample, column):
    if cell is None or (isinstance(cell, str) and not cell.strip()):
        return None
    try:
        number = float(cell)
    except (TypeError, ValueError):
        raise SystemExit(f"error: {path}: '{cell}' is not a number ({quantity}, {sample}, {column})")
    return None if math.isnan(number) else number


def read_values(path):
    """{(key, sample): (value, spread, replicas)} of a reproduction table; a table
    without the spread and replicas columns (before replicas) reads as one replica."""
    table = read_table(path, ["quantity", "sample", "ours"], "reproduction")
    keys = {quantity: key for key, quantity in QUANTITY.items()}
    spreads = table["spread"] if "spread" in table.columns else [None] * len(table)
    replicas = table["replicas"] if "replicas" in table.columns else [1] * len(table)
    measured = {}
    for quantity, sample, ours, spread, count in zip(table["quantity"], table["sample"], table["ours"], spreads,
                                                     replicas):
        if quantity not in keys:
            raise SystemExit(f"error: {path}: unknown quantity '{quantity}' (a reproduction table of another version?)")
        value = number_or_none(ours, path, quantity, sample, "ours")
        spread = number_or_none(spread, path, quantity, sample, "spread")
        count = number_or_none(count, path, quantity, sample, "replicas")
        measured[(keys[quantity], sample)] = (value, spread, 1 if count is None else int(count))
    return measured


COLUMNS = ["trend", "paper", "test", "ours", "verdict", "scatter", "note"]


def to_csv(rows, provenance):
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return csv_comment(provenance) + buffer.getvalue()


def to_markdown(rows, study, provenance):
    tally = {verdict: sum(row["verdict"] == verdict for row in rows) for verdict in VERDICTS}
    unknown = sum(row["verdict"] in ("holds", "does not hold") and row["scatter"].startswith("unknown")
                  for row in rows)
    lines = [f"# The paper's trends: study `{study}`", "",
             f"{tally['holds']} hold, {tally['does not hold']} do not, {tally['not resolved']} are not resolved "
             f"(true or false by less than the replicas' scatter), {tally['cannot tell']} cannot be told "
             "from this study's reproduction table"
             + (f"; {unknown} of the verdicts rest on values without a spread (scatter unknown)" if unknown else "")
             + ". Each trend is one inequality on that table's values "
             "(critical-state means unless it says otherwise); the bounds for 'comparable', 'much less' "
             "and 'about' are ours. A verdict is resolved when each inequality's margin exceeds its scatter, "
             "the standard deviation of the margin as the replicas vary (sqrt(s1^2 + s2^2) for a difference).",
             "",
             "| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    for row in rows:
        lines.append("| " + " | ".join(str(row[column]).replace("|", "\\|") for column in COLUMNS) + " |")
    lines += ["", "## Provenance", ""] + [f"- {key}: `{value}`" for key, value in provenance.items()]
    return "\n".join(lines) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("reproduction", help="the reproduction table, reproduction.csv")
    parser.add_argument("--study", required=True, help="the study's name, for the Markdown title")
    parser.add_argument("--csv", required=True, help="output: the trends as CSV")
    parser.add_argument("--markdown", required=True, help="output: the trends as Markdown")
    args = parser.parse_args(argv)
    rows = verdicts(read_values(args.reproduction))
    upstream = provenance_of_csv(args.reproduction)
    provenance = {"program": "workflow/scripts/trends_table.py", "study": args.study,
                  "reproduction table": args.reproduction}
    provenance.update({f"upstream {key}": value for key, value in upstream.items() if key != "program"})
    write_text(args.csv, to_csv(rows, provenance))
    write_text(args.markdown, to_markdown(rows, args.study, provenance))
    print(to_csv(rows, {}))


def from_snakemake(rule):
    return [rule.input[0], "--study", rule.params.study, "--csv", rule.output.csv, "--markdown",
            rule.output.markdown]


if __name__ == "__main__":
    run(main, from_snakemake, globals())
