"""Outputs written atomically (a temporary beside the file, then renamed onto it), so
that Snakemake never sees half a file. Standard library only: the trade study's stage
runner uses it without paying for outputs.py's imports."""
import os
from pathlib import Path


def temporary_for(path):
    """Where path is written before it is renamed onto path. The temporaries of earlier
    writers of path that were killed (SIGKILL leaves them) are removed first: no two
    jobs write one output, so any such file is stale."""
    path = Path(path)
    for stale in path.parent.glob(f".{path.name}.tmp-*"):
        stale.unlink(missing_ok=True)
    return path.with_name(f".{path.name}.tmp-{os.getpid()}{path.suffix}")


def write_text(path, text):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = temporary_for(path)
    temporary.write_text(text)
    os.replace(temporary, path)
