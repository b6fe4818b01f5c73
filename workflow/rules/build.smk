# The program is built by the workflow itself, so a fresh clone needs only `snakemake`.
#
# The rule runs only when the program is missing. When it exists, onstart brings it up
# to date (an incremental build, a no-op when nothing changed) after the plan is made
# and before any job runs. The stages take the program as an ancient input, so a
# rebuild never reruns them; PHYSICS_VERSION does (common.smk). The build stays out of
# the plan on purpose: in Snakemake 7 a job downstream of a planned job through an
# ancient input is never checked for its own reasons (a changed knob, a changed
# PHYSICS_VERSION), so a planned build would hide them.

BUILD_COMMAND = (
    "cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release"
    " && cmake --build build --target polyshear -j {threads}"
)


rule build:
    output:
        POLYSHEAR,
    log:
        f"{LOGS}/build.log",
    benchmark:
        f"{BENCHMARKS}/build.tsv"
    threads: workflow.cores
    conda:
        "../envs/polyshear.yaml"
    shell:
        f"({BUILD_COMMAND} && touch {{output}}) > {{log}} 2>&1"


onstart:
    if os.path.exists(POLYSHEAR):
        os.makedirs(LOGS, exist_ok=True)
        print(f"bringing {POLYSHEAR} up to date (log: {LOGS}/build-update.log)")
        shell(f"({BUILD_COMMAND.format(threads=workflow.cores)}) > {LOGS}/build-update.log 2>&1")
