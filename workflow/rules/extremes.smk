# Stability at the extremes (issue 7): the engine alone on small scenes at extreme
# friction, size ratio, confinement, time step, shape and order, and on long rests,
# one row each (scenes and measures: src/protocol/extremes.hpp). It needs no sample,
# so it runs beside the study, when extremes.enabled.

EXTREMES = config["extremes"]


rule extremes_table:
    input:
        **PROGRAM_INPUTS,
    output:
        csv=f"{RESULTS}/tradeoff/extremes.csv",
        markdown=f"{RESULTS}/tradeoff/extremes.md",
    params:
        program=POLYSHEAR,
        steps_scale=EXTREMES["steps_scale"],
        sweep_method=config["physics"]["sweep_method"],
        subspace=subspace_flags(config["physics"]),
    log:
        f"{LOGS}/extremes_table.log",
    benchmark:
        f"{BENCHMARKS}/extremes_table.tsv"
    threads: 1  # the scenes are a few hundred bodies at most: one thread each
    conda:
        "../envs/polyshear.yaml"
    shell:
        "{params.program} extremes --steps-scale {params.steps_scale} --threads {threads}"
        " --sweep-method {params.sweep_method}{params.subspace}"
        " -o {output.csv} --markdown {output.markdown} > {log} 2>&1"


rule extremes_all:
    input:
        rules.extremes_table.output if EXTREMES["enabled"] else [],
