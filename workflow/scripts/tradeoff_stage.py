"""One stage of one trade-study run (compress, shear, export of the series, analyze),
run so that its failure is recorded instead of stopping the workflow: the trade study
measures settings, and a setting under which a run fails (a compression that reaches
no equilibrium within --max-time) is a result, a row of its table, not a reason to
lose every other row.

The stage's command runs with its stdout and stderr in LOG. Whatever it does, STATUS
is written (JSON), and this script exits 0:
  {"finished": true, "stage": STAGE}                       the command exited 0
  {"finished": false, "stage": STAGE, "exit_status": N,    it exited N != 0 (or was
   "reason": "<the last line of its log>"}                   killed: N < 0, the signal)
A stage given --after STATUS files runs only when each of them says finished; else it
does not run and writes the first unfinished one's status as its own, so that the last
stage's STATUS carries the run's outcome and the first failure's reason. Only this
script's own errors (a bad argument, a status file that cannot be read) stop it with a
non-zero exit, and so does a command that cannot be started at all (no program):
that is a broken setup, not a result.

The study's own stages (workflow/rules/protocol.smk) do not use this: there a failure
stops the workflow, as it should. Standard library only, and run by the rules' shell
with Snakemake's own interpreter: the stage's benchmark (its cost in the table) should
hold the program's time, not an interpreter's imports."""
import argparse
import json
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from atomic import write_text  # noqa: E402


def write_status(path, status):
    """Writes the status atomically (a killed writer leaves no half a status)."""
    write_text(path, json.dumps(status, sort_keys=True) + "\n")


def read_status(path):
    """A stage's status (the dict it wrote), or a one-line SystemExit."""
    try:
        status = json.loads(Path(path).read_text())
    except (OSError, ValueError) as error:
        raise SystemExit(f"error: {path}: not a stage status ({error})")
    if not isinstance(status, dict) or not isinstance(status.get("finished"), bool) or "stage" not in status:
        raise SystemExit(f"error: {path}: not a stage status (no 'finished' and 'stage')")
    return status


# the line CLI11 (the program's command-line parser) ends its errors with, which says nothing of why
CLI_TRAILER = "Run with --help for more information."


def last_line(path):
    """The last non-blank line of a log (above CLI11's trailer), or a note that it has none."""
    try:
        lines = [line.strip() for line in Path(path).read_text(errors="replace").splitlines() if line.strip()]
    except OSError as error:
        return f"(no log: {error})"
    lines = [line for line in lines if line != CLI_TRAILER] or lines
    return lines[-1] if lines else "(the log is empty)"


def run_stage(stage, command, log, after=()):
    """The status of the stage: its command run with its output in log, unless a status
    in after is unfinished (then that one, unchanged)."""
    for path in after:
        status = read_status(path)
        if not status["finished"]:
            Path(log).write_text(f"not run: {status['stage']} did not finish: {status.get('reason', '')}\n")
            return status
    with open(log, "w") as handle:
        try:
            exit_status = subprocess.run(command, stdout=handle, stderr=subprocess.STDOUT).returncode
        except OSError as error:  # no program to run: the setup is broken, not the setting
            raise SystemExit(f"error: cannot run {command[0]}: {error}")
    if exit_status == 0:
        return {"finished": True, "stage": stage}
    return {"finished": False, "stage": stage, "exit_status": exit_status, "reason": last_line(log)}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--stage", required=True, help="the stage's name, for its status (compress, shear, ...)")
    parser.add_argument("--status", required=True, help="output: the stage's status (JSON)")
    parser.add_argument("--log", required=True, help="output: the command's stdout and stderr")
    parser.add_argument("--after", action="append", default=[], help="an earlier stage's status; repeatable")
    parser.add_argument("command", nargs=argparse.REMAINDER, help="-- the command and its arguments")
    args = parser.parse_args(argv)
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command:
        parser.error("no command given (after --)")
    Path(args.log).parent.mkdir(parents=True, exist_ok=True)
    status = run_stage(args.stage, command, args.log, args.after)
    write_status(args.status, status)
    print(json.dumps(status, sort_keys=True))


if __name__ == "__main__":
    main()
