"""What every figure and table script shares: provenance in, atomic files out."""
import json
import os
from pathlib import Path

import h5py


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
    return {key: (value.decode() if isinstance(value, bytes) else str(value)) for key, value in attrs.items()}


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


def _temporary(path):
    path = Path(path)
    return path.with_name(f".{path.name}.tmp-{os.getpid()}{path.suffix}")


def write_text(path, text):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = _temporary(path)
    temporary.write_text(text)
    os.replace(temporary, path)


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
        temporary = _temporary(path)
        figure.savefig(temporary, format=suffix, dpi=dpi, metadata=metadata)
        os.replace(temporary, path)
