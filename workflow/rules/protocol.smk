# Stages 2-4: deposit, isotropic compression and triaxial shear of each sample.


rule deposit:
    input:
        **PROGRAM_INPUTS,
        shapes=deposit_shapes,
    output:
        f"{RESULTS}/{{sample}}/deposit.h5",
    params:
        program=POLYSHEAR,
        flags=deposit_flags,
    log:
        f"{LOGS}/{{sample}}/deposit.log",
    benchmark:
        f"{BENCHMARKS}/{{sample}}/deposit.tsv"
    threads: 1
    conda:
        "../envs/polyshear.yaml"
    shell:
        "{params.program} deposit {params.flags} -o {output} > {log} 2>&1"


rule compress:
    input:
        **PROGRAM_INPUTS,
        packing=f"{RESULTS}/{{sample}}/deposit.h5",
    output:
        f"{RESULTS}/{{sample}}/compress.h5",
    params:
        program=POLYSHEAR,
        flags=compress_flags,
    log:
        f"{LOGS}/{{sample}}/compress.log",
    benchmark:
        f"{BENCHMARKS}/{{sample}}/compress.tsv"
    threads: run_threads
    conda:
        "../envs/polyshear.yaml"
    shell:
        compress_command("{input.packing}", "{output}") + " > {log} 2>&1"


rule shear:
    input:
        **PROGRAM_INPUTS,
        packing=f"{RESULTS}/{{sample}}/compress.h5",
    output:
        f"{RESULTS}/{{sample}}/shear.h5",
    params:
        program=POLYSHEAR,
        flags=shear_flags,
    log:
        f"{LOGS}/{{sample}}/shear.log",
    benchmark:
        f"{BENCHMARKS}/{{sample}}/shear.tsv"
    threads: run_threads
    conda:
        "../envs/polyshear.yaml"
    shell:
        shear_command("{input.packing}", "{output}") + " > {log} 2>&1"


rule protocol_all:
    input:
        expand(f"{RESULTS}/{{sample}}/shear.h5", sample=RUNS),
        expand(f"{RESULTS}/tables/{{sample}}_series.csv", sample=RUNS),
        expand(f"{RESULTS}/tables/{{sample}}_snapshots.csv", sample=RUNS),


rule series_table:
    input:
        **PROGRAM_INPUTS,
        shear=f"{RESULTS}/{{sample}}/shear.h5",
    output:
        f"{RESULTS}/tables/{{sample}}_series.csv",
    params:
        program=POLYSHEAR,
    log:
        f"{LOGS}/{{sample}}/series_table.log",
    benchmark:
        f"{BENCHMARKS}/{{sample}}/series_table.tsv"
    threads: 1
    conda:
        "../envs/polyshear.yaml"
    shell:
        series_command("{input.shear}", "{output}") + " > {log} 2>&1"


rule analyze:
    input:
        **PROGRAM_INPUTS,
        shear=f"{RESULTS}/{{sample}}/shear.h5",
    output:
        snapshots=f"{RESULTS}/tables/{{sample}}_snapshots.csv",
        angular=f"{RESULTS}/tables/{{sample}}_angular.csv",
        pdf=f"{RESULTS}/tables/{{sample}}_force_pdf.csv",
        connectivity=f"{RESULTS}/tables/{{sample}}_connectivity.csv",
    params:
        program=POLYSHEAR,
    log:
        f"{LOGS}/{{sample}}/analyze.log",
    benchmark:
        f"{BENCHMARKS}/{{sample}}/analyze.tsv"
    threads: 1
    conda:
        "../envs/polyshear.yaml"
    shell:
        analyze_command("{input.shear}", "{output.snapshots}", "{output.angular}", "{output.pdf}",
                        "{output.connectivity}") + " > {log} 2>&1"
