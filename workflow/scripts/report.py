"""The study's report: one self-contained HTML page with every figure (PNG embedded)
and the tables, each with its caption and the provenance of the inputs.

Snakemake's own `--report` needs the network (it fetches its licence text), so the
report is a rule of the workflow instead."""
import argparse
import base64
import html
import sys
from pathlib import Path


sys.path.insert(0, str(Path(__file__).resolve().parent))
from outputs import provenance_of_csv, read_table, run, write_text  # noqa: E402

CAPTIONS = {
    "fig02": "Examples of generated polyhedra (paper figure 2).",
    "shape_library": "The shape library: vertex and face counts, elongation, flatness, sphericity.",
    "fig03": "The samples after isotropic compression, walls not shown (paper figure 3).",
    "fig04": "Normalised shear stress q/p against the shear strain (paper figure 4).",
    "fig05": "Volumetric strain against the shear strain (paper figure 5).",
    "fig06": "Stress-dilatancy: friction angle against dilatancy angle (paper figure 6).",
    "fig07": "Coordination number against the shear strain (paper figure 7).",
    "fig08": "Connectivity P(c) at the critical state (paper figure 8).",
    "fig11": "Angular functions P, <f_n>, <f_t>, <l> with their harmonic fits (paper figure 11).",
    "fig12": "Fabric and force anisotropies against the shear strain (paper figure 12).",
    "fig13": "q/p against the stress-force-fabric prediction (2/5)(a + a_l + a_n + a_t) (paper figure 13).",
    "fig14": "Force map: branch segments of a vertical slab, width proportional to f_n (paper figure 14).",
    "fig15": "Pdf of the normal forces, log-linear and log-log, with the fits (paper figure 15).",
    "fig01": "Simple, double and triple contacts between two polyhedra, the strongest pair of each class of the "
             "last S1 snapshot: contact points red, normal black (paper figure 1).",
    "fig16": "Partial shear stresses q_s/p, q_d/p, q_t/p and their sum against the shear strain (paper figure 16).",
    "fig17": "Proportions k_s, k_d, k_t (dashed) and relative mean forces f_s, f_d, f_t (full) against the shear "
             "strain (paper figure 17).",
    "fig18": "Signed partial fabric anisotropies a'_s, a'_d, a'_t against the shear strain (paper figure 18).",
    "fig19": "Force map coloured by contact class: simple red, double green, triple blue, width proportional to "
             "f_n (paper figure 19).",
    "fig20": "Pdfs of the normal force at simple, double and triple contacts, log-linear and log-log "
             "(paper figure 20).",
    "fig21": "Proportions of each class in the strong (f_n > <f_n>, full) and weak (dashed) networks against the "
             "shear strain (paper figure 21).",
}


def figure_section(path):
    path = Path(path)
    if not path.is_file():
        raise SystemExit(f"error: {path}: no such file")
    data = base64.b64encode(path.read_bytes()).decode()
    caption = CAPTIONS.get(path.stem, path.stem)
    return (f'<figure id="{path.stem}"><img src="data:image/png;base64,{data}" alt="{path.stem}">'
            f"<figcaption><b>{path.stem}</b>: {html.escape(caption)}</figcaption></figure>\n")


def table_section(path, title):
    table = read_table(path, [], title)
    facts = provenance_of_csv(path)
    return (f"<h2>{html.escape(title)}</h2>\n<p class=prov>{html.escape(facts.get('program', ''))}</p>\n"
            + table.to_html(index=False, na_rep="", float_format=lambda v: f"{v:.4g}", border=0) + "\n")


def report(study, figures, tables):
    parts = [f"<!doctype html><html><head><meta charset=utf-8><title>polyshear: {html.escape(study)}</title>",
             "<style>body{font-family:sans-serif;max-width:1100px;margin:auto}img{max-width:100%}"
             "figure{margin:2em 0}table{border-collapse:collapse;font-size:small}td,th{padding:2px 6px;"
             "border-bottom:1px solid #ddd}.prov{color:#666;font-size:small}</style></head><body>",
             f"<h1>polyshear study '{html.escape(study)}'</h1>",
             "<p>Azéma, Radjai &amp; Saussine (2009) reproduced from one config; every figure and number below "
             "was computed by the pipeline.</p>"]
    parts += [table_section(path, title) for title, path in tables]
    parts += [figure_section(path) for path in figures]
    parts.append("</body></html>\n")
    return "".join(parts)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--study", required=True)
    parser.add_argument("--figure", action="append", default=[], help="a PNG figure; repeatable")
    parser.add_argument("--table", nargs=2, action="append", default=[], metavar=("TITLE", "CSV"))
    parser.add_argument("--output", required=True)
    args = parser.parse_args(argv)
    write_text(args.output, report(args.study, args.figure, args.table))


def from_snakemake(rule):
    argv = ["--study", rule.params.study, "--output", rule.output[0]]
    for path in rule.input.figures:
        argv += ["--figure", path]
    for title, path in zip(rule.params.table_titles, rule.input.tables):
        argv += ["--table", title, path]
    return argv


if __name__ == "__main__":
    run(main, from_snakemake, globals())
