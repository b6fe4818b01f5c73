# Snakemake 7 profile for a SLURM cluster: every job is one sbatch submission with
# the rule's threads, memory (MB) and run time (minutes).
#   export SBATCH_PARTITION=<partition> SBATCH_ACCOUNT=<account>   # read by sbatch itself
#   snakemake --profile workflow/profiles/slurm --configfile config/paper.yaml
# Resources below are sized for config/paper.yaml (36 933 polyhedra, 19 998
# spheres); README "On a cluster" says where each figure comes from and how to
# lower them for smaller studies (--set-resources on the command line wins).
#
# This profile targets Snakemake 7 (Debian 12 ships 7.21): `cluster:` submits each job
# with sbatch. Snakemake 8 dropped `cluster:`; there the same profile becomes
#   executor: slurm                      # pip install snakemake-executor-plugin-slurm
#   default-resources: [slurm_partition=<partition>, slurm_account=<account>, mem_mb=1000, runtime=30]
#   set-resources: (unchanged)           # and set-threads, restart-times, jobs: unchanged
# or, keeping this sbatch line, `executor: cluster-generic` with
# `cluster-generic-submit-cmd:` and `cluster-generic-status-cmd: status.py`.
cluster: >-
  mkdir -p results/slurm &&
  sbatch --parsable
  --job-name=polyshear-{rule}
  --cpus-per-task={threads}
  --mem={resources.mem_mb}
  --time={resources.runtime}
  --output=results/slurm/{rule}-%j.log
cluster-status: status.py
cluster-cancel: scancel
jobs: 50
# caps the cores of all running jobs together; the program is built before any
# submission on the submitting machine (onstart, workflow/rules/build.smk), with at
# most its own cores
cores: 256
latency-wait: 60
# a killed shear resumes from its checkpoint (results/<study>/<sample>/shear.h5.checkpoint,
# written every shear.checkpoint_every s), so a resubmission carries a run past the
# partition's time limit
restart-times: 3
max-jobs-per-second: 5
keep-going: true
rerun-incomplete: true
printshellcmds: true
default-resources:
  - mem_mb=1000
  - runtime=30
# Every rule not named below takes these. Measured at the default study's sizes
# (results/default/benchmarks/*.tsv, 2-core machine): the figures, tables and report
# take 2-4 s and 100-150 MB, the extremes table 17 s and 21 MB at steps_scale 0.5
# (paper.yaml runs it at 1: ~35 s), each trade-study deposit, analysis and series
# under 1 s and 10 MB.
set-resources:
  - deposit:mem_mb=2000
  - deposit:runtime=120
  # compress, shear: a timed slice of S1 at the paper's 36 933 polyhedra peaked at
  # 473 MB on 1 and 2 threads (docs/benchmarks.md, "The paper's S1 size"); 4x that for
  # the snapshots a shear holds until written and the checkpoint's copy. Its shear is
  # projected at <= 96 h on 2 threads (paper.yaml's), so it spans two 48 h submissions,
  # resumed from its checkpoint (restart-times below)
  - compress:mem_mb=2000
  - compress:runtime=2880
  - shear:mem_mb=2000
  - shear:runtime=2880
  - analyze:mem_mb=4000
  - analyze:runtime=240
  - series_table:mem_mb=2000
  # the trade study's compressions and shears, 100 polyhedra / 200 spheres to 2 %
  # strain (config.yaml): at most 184 s and 21 MB each (the reference, tolerance
  # 1e-6); config/tradeoff.yaml's 1000 grains to 10 % with the same reference is
  # ~10 x the grains and ~5 x the strain: an estimate of hours, so 24 h with the
  # checkpoint carrying a run past it
  - tradeoff_compress:mem_mb=2000
  - tradeoff_compress:runtime=1440
  - tradeoff_shear:mem_mb=2000
  - tradeoff_shear:runtime=1440
