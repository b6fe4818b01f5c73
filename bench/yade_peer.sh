#!/usr/bin/env bash
# Peer comparison with the soft-contact DEM code Yade: the same triaxial test of a
# compressed polyshear sphere packing in both codes, side by side (docs/benchmarks.md,
# "Peer comparison: Yade").
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
python=/usr/bin/python3

usage() {
  cat <<EOF
Usage: bench/yade_peer.sh --packing COMPRESS.h5 [options]

Runs the triaxial test of \`polyshear shear\` (top wall down at 0.1 m/s, bottom fixed,
lateral walls at sigma0 = 10 kPa, friction 0.5, frictionless walls, no gravity) on a
compressed polyshear sphere packing, and the same test in Yade on the same spheres;
prints both wall times, steps, s per particle-step and q/p, eps_p against dH/H0 from
the wall stresses of both, and writes both curves to OUT/curves.csv.

Options:
  --packing FILE     compressed sphere packing (polyshear compress output), required
  --strain S         vertical strain dH/H0 to reach (default 0.3; e.g. 0.02 to try it)
  --threads N        threads of both codes (default 1)
  --out DIR          output directory (default bench-out/yade_peer)
  --polyshear PATH   the polyshear program (default \$POLYSHEAR, else build/polyshear)
  --yade PATH        the Yade program (default \$YADE, else yade)
  --safety F         Yade's dt = F x PWaveTimeStep() (default 0.5)
  --damping D        Yade's numerical (Cundall) damping (default 0.2)
  --window W         q/p at each sampled strain: mean over dH/H0 +- W (default 0.005; 0 interpolates)
  --only WHICH       run only 'polyshear' or 'yade' (the other's outputs in OUT are reused)
  -h, --help         this help

Exit codes: 0 done, or skipped because Yade is not installed (a message says so);
2 bad usage or missing input; 3 a polyshear command failed; 4 Yade failed.
Outputs in OUT: particles.csv, box.json, shear.h5, polyshear_series.csv, polyshear.log,
polyshear_wall.txt, yade_series.csv, yade_info.json, yade.log, curves.csv, summary.json,
summary.txt.
EOF
}

packing="" strain=0.3 threads=1 out="$root/bench-out/yade_peer"
polyshear=${POLYSHEAR:-$root/build/polyshear} yade=${YADE:-yade} safety=0.5 damping=0.2 window=0.005 only=""
while (($#)); do
  case $1 in
    --packing) packing=$2; shift 2 ;;
    --strain) strain=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --polyshear) polyshear=$2; shift 2 ;;
    --yade) yade=$2; shift 2 ;;
    --safety) safety=$2; shift 2 ;;
    --damping) damping=$2; shift 2 ;;
    --window) window=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "yade_peer: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done

if ! command -v "$yade" >/dev/null 2>&1; then
  echo "yade_peer: SKIPPED: Yade is not installed ('$yade' not found; apt-get install yade, or --yade PATH)"
  exit 0
fi
[[ -n $packing ]] || { echo "yade_peer: --packing is required (see --help)" >&2; exit 2; }
[[ -f $packing ]] || { echo "yade_peer: no packing file $packing" >&2; exit 2; }
[[ -x $polyshear ]] || command -v "$polyshear" >/dev/null 2>&1 ||
  { echo "yade_peer: no polyshear program $polyshear (--polyshear PATH or POLYSHEAR=...)" >&2; exit 2; }
[[ $only == "" || $only == polyshear || $only == yade ]] || { echo "yade_peer: --only polyshear|yade" >&2; exit 2; }

mkdir -p "$out"
packing=$(cd "$(dirname "$packing")" && pwd)/$(basename "$packing")
out=$(cd "$out" && pwd)
log() { echo "[yade_peer $(date +%H:%M:%S)] $*"; }

log "packing $packing, strain $strain, threads $threads -> $out"
"$polyshear" export "$packing" --particles "$out/particles.csv" >"$out/export.log" 2>&1 ||
  { cat "$out/export.log"; exit 3; }
"$python" "$here/yade_compare.py" box "$packing" "$out/box.json"

if [[ $only != yade ]]; then
  # polyshear shear resumes from OUTPUT.checkpoint: start afresh
  rm -f "$out/shear.h5" "$out/shear.h5.checkpoint"
  log "polyshear shear ($polyshear)"
  start=$(date +%s.%N)
  "$polyshear" shear -i "$packing" -o "$out/shear.h5" --friction 0.5 --wall-friction 0 --restitution 0 \
    --dt 0.0002 --theta 0.5 --tolerance 0.0001666 --max-sweeps 1000 --gravity 0 --confining 10000.0 \
    --face-points 3 --feature-tolerance 0.001 --wall-speed-limit 0.25 --velocity 0.1 \
    --max-strain "$strain" --snapshots "$strain" --series-every 10 --threads "$threads" \
    >"$out/polyshear.log" 2>&1 || { tail -5 "$out/polyshear.log"; exit 3; }
  end=$(date +%s.%N)
  "$python" -c "print(f'{$end - $start:.3f}')" >"$out/polyshear_wall.txt"
  "$polyshear" export "$out/shear.h5" --series "$out/polyshear_series.csv" >>"$out/export.log" 2>&1 ||
    { cat "$out/export.log"; exit 3; }
  log "polyshear done in $(cat "$out/polyshear_wall.txt") s"
fi

if [[ $only != polyshear ]]; then
  log "yade ($("$yade" --version 2>&1 | head -1))"
  start=$(date +%s.%N)
  "$yade" -n -x -j "$threads" "$here/yade_triaxial.py" -- --particles "$out/particles.csv" --box "$out/box.json" \
    --out "$out" --strain "$strain" --safety "$safety" --damping "$damping" >"$out/yade.log" 2>&1 || { tail -20 "$out/yade.log"; exit 4; }
  end=$(date +%s.%N)
  log "yade done in $("$python" -c "print(f'{$end - $start:.1f}')") s (start, re-equilibration and shear)"
  grep '^yade_triaxial:' "$out/yade.log" || true
fi

for f in shear.h5 polyshear_wall.txt yade_series.csv yade_info.json; do
  [[ -f $out/$f ]] || { echo "yade_peer: $out/$f missing (run without --only)" >&2; exit 2; }
done
"$python" "$here/yade_compare.py" compare --polyshear "$out/shear.h5" --polyshear-wall "$(cat "$out/polyshear_wall.txt")" \
  --threads "$threads" --yade-dir "$out" --csv "$out/curves.csv" --json "$out/summary.json" --window "$window" |
  tee "$out/summary.txt"
