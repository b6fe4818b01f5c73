"""What every figure and table script shares: provenance in, atomic files out."""
import contextlib
import json
import os
import sys
from pathlib import Path

import h5py
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))
from atomic import temporary_for, write_text  # noqa: E402,F401  (write_text: every script's, from here)


def text(value):
    """An HDF5 string attribute as str (h5py gives bytes for fixed-length strings)."""
    return value.decode() if isinstance(value, bytes) else str(value)


def open_polyshear_h5(path, kind):
    """Opens a polyshear HDF5 file of the given kind, or stops with a one-line error."""
    path = Path(path)
    if not path.is_file():
        raise SystemExit(f"error: {path}: no such file")
    try:
        handle = h5py.File(path, "r")
    except OSError as error:
        raise SystemExit(f"error: {path}: not a readable HDF5 file ({error})")
    found = text(handle.attrs.get("polyshear_kind", b""))
    if found != kind:
        handle.close()
        what = f"a '{found}' file" if found else "not a polyshear file"
        raise SystemExit(f"error: {path}: {what}, expected a '{kind}' file")
    return handle


def snapshot_index(handle, path, snapshot=-1):
    """The index of snapshot `snapshot` (negative: from the last) of an open shear file,
    or stops with a one-line error when the file holds no such snapshot."""
    group = handle.get("snapshots")
    count = int(group.attrs.get("count", 0)) if group is not None else 0
    if count == 0:
        raise SystemExit(f"error: {path}: the file holds no snapshot")
    index = snapshot if snapshot >= 0 else count + snapshot
    if not 0 <= index < count:
        raise SystemExit(f"error: {path}: no snapshot {snapshot} (the file holds {count})")
    return index


def provenance_of_h5(path):
    """The /provenance attributes of a polyshear HDF5 file, as a dict of strings."""
    path = Path(path)
    if not path.is_file():
        raise SystemExit(f"error: {path}: no such file")
    try:
        with h5py.File(path, "r") as handle:
            if "polyshear_kind" not in handle.attrs:
                raise SystemExit(f"error: {path}: not a polyshear file (no 'polyshear_kind' attribute)")
            group = handle.get("provenance")
            attrs = dict(group.attrs) if group is not None else {}
    except OSError as error:
        raise SystemExit(f"error: {path}: not a readable HDF5 file ({error})")
    return {key: text(value) for key, value in attrs.items()}


def read_table(path, columns, what):
    """A polyshear CSV table holding at least `columns` (its '# ' provenance lines
    skipped), or a one-line SystemExit naming the file and what is wrong."""
    path = Path(path)
    if not path.is_file():
        raise SystemExit(f"error: {path}: no such file")
    try:
        table = pd.read_csv(path, comment="#")
    except (OSError, UnicodeDecodeError, pd.errors.ParserError, pd.errors.EmptyDataError) as error:
        raise SystemExit(f"error: {path}: cannot read the {what} table ({error})")
    missing = [column for column in columns if column not in table.columns]
    if missing:
        raise SystemExit(f"error: {path}: missing columns {missing}")
    return table


def provenance_of_csv(path):
    """The '# key: value' comment lines at the head of a polyshear CSV."""
    facts = {}
    with open(path) as handle:
        for line in handle:
            if not line.startswith("#"):
                break
            key, _, value = line[1:].strip().partition(": ")
            if value:
                facts[key] = value
            else:
                facts["program"] = key
    return facts


def csv_comment(provenance):
    return "".join(f"# {key}: {value}\n" for key, value in provenance.items())


def save_figure(figure, paths, provenance, dpi):
    """Saves a matplotlib figure to each path (format from the suffix), atomically,
    with the provenance in the file's metadata."""
    summary = json.dumps(provenance, sort_keys=True)
    for path in paths:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        suffix = path.suffix.lower().lstrip(".")
        if suffix == "png":
            metadata = {"Software": "polyshear", "Description": summary}
        elif suffix == "pdf":
            metadata = {"Creator": "polyshear", "Subject": summary, "CreationDate": None}
        else:
            raise SystemExit(f"error: {path}: unsupported figure format '{suffix}' (png or pdf)")
        temporary = temporary_for(path)
        figure.savefig(temporary, format=suffix, dpi=dpi, metadata=metadata)
        os.replace(temporary, path)


def sample_arguments(rule, *inputs):
    """`--sample NAME FILE...` for each of a rule's samples (params.samples): its file in
    rule.input, or with named inputs given, its file in each of those input lists."""
    files = zip(*(getattr(rule.input, key) for key in inputs)) if inputs else ((path,) for path in rule.input)
    arguments = []
    for name, paths in zip(rule.params.samples, files):
        arguments += ["--sample", name, *paths]
    return arguments


DEFAULT_DPI = 200


def add_figure_arguments(parser):
    """Registers the options every figure script shares on an argparse parser: --dpi
    (the resolution of raster outputs) and --output (repeatable, one file per format).
    figure_arguments() builds the matching argv for a figure rule."""
    parser.add_argument("--dpi", type=int, default=DEFAULT_DPI,
                        help=f"resolution of raster (.png) outputs in dots per inch (default {DEFAULT_DPI})")
    parser.add_argument("--output", action="append", required=True, help="figure file (.png or .pdf); repeatable")
    return parser


def figure_arguments(rule):
    """The resolution and the PNG + PDF outputs of a figure rule (the options that
    add_figure_arguments() registers)."""
    return ["--dpi", rule.params.dpi, "--output", rule.output.png, "--output", rule.output.pdf]


def run(main, arguments_from_snakemake, namespace):
    """Runs a script's main() from the command line, or from Snakemake's `script:`
    directive (argv built from the rule, output logged to the rule's log)."""
    rule = namespace.get("snakemake")
    if rule is None:
        return main()
    with open(rule.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        try:
            return main([str(argument) for argument in arguments_from_snakemake(rule)])
        except SystemExit as stop:
            if stop.code not in (None, 0):
                print(stop.code, file=sys.stderr)
            raise
