#!/usr/bin/env bash
# README command 1: set up, then run the study of CONFIG (default config/config.yaml).
# Extra arguments go to snakemake, e.g. tools/study.sh config/paper.yaml --until shapes
set -euo pipefail
cd "$(dirname "$0")/.."
config=${1:-config/config.yaml}
shift || true
tools/setup.sh polyshear
exec snakemake --cores all --configfile "$config" "$@"
