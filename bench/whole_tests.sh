#!/usr/bin/env bash
# Whole tests of a solver option (issue 14: "nothing of the physics may move"): three
# compressed packings (deposit seeds 1-3, or those $SEEDS lists) prepared as the default
# study prepares its sample, each sheared with the default solver and with the flags
# given, then compared within the packings' scatter by bench/solver_whole_tests.py. A
# stage whose output exists is skipped and a shear resumes from its checkpoint, so a
# run killed anywhere (a session's end) goes on where it stopped when the same command
# runs again.
#
#   bench/whole_tests.sh OUT spheres|polyhedra PARTICLES "NEW FLAGS" [JOBS [MAX_STRAIN]]
#   e.g. bench/whole_tests.sh /work/whole-subspace spheres 1000 "--subspace-every 10" 2
#
# The program's defaults are the default study's physics; the preparation is the
# sample's: spheres compacted frictionless, polyhedra from a 1 000-shape library at a
# deposit solid fraction of 0.08, compacted at friction 0.12 (config schema). Each
# shear runs on one thread, JOBS of them at once (default 1), to MAX_STRAIN (0.3).
# Writes OUT/seed<k>/{deposit,compress,old,new}.h5 and OUT/whole.{csv,png}. The program
# is build/polyshear, or $POLYSHEAR; the seeds 1 2 3, or $SEEDS (e.g. SEEDS="1 2 3 4 5 6":
# more packings estimate the scatter the verdict rests on more closely).
set -euo pipefail
if [ $# -lt 4 ]; then
  sed -n '2,20p' "$0" >&2
  exit 2
fi
out=$1 kind=$2 particles=$3 new_flags=$4 jobs=${5:-1} strain=${6:-0.3}
root="$(cd "$(dirname "$0")/.." && pwd)"
program="${POLYSHEAR:-$root/build/polyshear}"  # a copy pinned to one commit outlives rebuilds
read -r -a seeds <<< "${SEEDS:-1 2 3}"
for seed in "${seeds[@]}"; do
  [[ $seed =~ ^[0-9]+$ ]] || { echo "whole_tests: SEEDS '${SEEDS}': deposit seeds, whole numbers" >&2; exit 2; }
done
((${#seeds[@]} >= 2)) || { echo "whole_tests: SEEDS '${SEEDS:-}': two packings at least (the scatter)" >&2; exit 2; }
[ -x "$program" ] || { echo "whole_tests: $program not built (tools/setup.sh)" >&2; exit 1; }
case $kind in
  spheres) deposit_flags=() compaction=0 ;;
  polyhedra) deposit_flags=(--shapes "$out/shapes.h5" --initial-solid-fraction 0.08) compaction=0.12 ;;
  *) echo "whole_tests: kind '$kind': spheres or polyhedra" >&2; exit 2 ;;
esac
mkdir -p "$out"
# the program writes each output atomically, so an existing file is a finished stage
if [ "$kind" = polyhedra ] && [ ! -f "$out/shapes.h5" ]; then
  "$program" shapes --count 1000 --seed 1 -o "$out/shapes.h5" > "$out/shapes.log" 2>&1
fi
for seed in "${seeds[@]}"; do
  dir="$out/seed$seed"
  mkdir -p "$dir"
  [ -f "$dir/deposit.h5" ] || "$program" deposit --particles "$particles" --seed "$seed" "${deposit_flags[@]}" \
    -o "$dir/deposit.h5" > "$dir/deposit.log" 2>&1
  [ -f "$dir/compress.h5" ] || "$program" compress -i "$dir/deposit.h5" -o "$dir/compress.h5" \
    --compaction-friction "$compaction" --threads 1 > "$dir/compress.log" 2>&1
done
# two shears a packing, JOBS at a time; new_flags is split into words on purpose
for seed in "${seeds[@]}"; do
  for variant in old new; do
    echo "$seed $variant"
  done
done | xargs -P "$jobs" -L 1 bash -c '
  out=$0 new_flags=$1 program=$2 strain=$3 seed=$4 variant=$5
  dir="$out/seed$seed"; flags=""; [ "$variant" = new ] && flags="$new_flags"
  [ -f "$dir/$variant.h5" ] || "$program" shear -i "$dir/compress.h5" -o "$dir/$variant.h5" --max-strain "$strain" \
    --snapshots "$strain" --threads 1 $flags >> "$dir/$variant.log" 2>&1' "$out" "$new_flags" "$program" "$strain"
pairs=()
for seed in "${seeds[@]}"; do pairs+=(--pair "seed$seed" "$out/seed$seed/old.h5" "$out/seed$seed/new.h5"); done
/usr/bin/python3 "$root/bench/solver_whole_tests.py" "${pairs[@]}" --figure "$out/whole.png" --csv "$out/whole.csv" \
  --window "$(/usr/bin/python3 -c "print(2 * $strain / 3)")" "$strain"
