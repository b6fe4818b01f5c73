# Snakemake 7 profile for a SLURM cluster: every job is one sbatch submission with
# the rule's threads, memory (MB) and run time (minutes).
#   export SBATCH_PARTITION=<partition> SBATCH_ACCOUNT=<account>   # read by sbatch itself
#   snakemake --profile workflow/profiles/slurm --configfile config/paper.yaml
# Resources below are sized for config/paper.yaml (36 933 polyhedra, 19 998
# spheres); README "On a cluster" says where each figure comes from and how to
# lower them for smaller studies (--set-resources on the command line wins).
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
set-resources:
  - deposit:mem_mb=2000
  - deposit:runtime=120
  - compress:mem_mb=4000
  - compress:runtime=2880
  - shear:mem_mb=4000
  - shear:runtime=2880
  - analyze:mem_mb=4000
  - analyze:runtime=240
  - series_table:mem_mb=2000
