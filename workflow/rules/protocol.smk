# Stages 2-4: deposit, isotropic compression and triaxial shear of each sample.


rule deposit:
    input:
        program=POLYSHEAR,
    output:
        f"{RESULTS}/{{sample}}/deposit.h5",
    params:
        flags=deposit_flags,
    log:
        f"{LOGS}/{{sample}}/deposit.log",
    benchmark:
        f"{BENCHMARKS}/{{sample}}/deposit.tsv"
    threads: 1
    conda:
        "../envs/polyshear.yaml"
    shell:
        "{input.program} deposit {params.flags} -o {output} > {log} 2>&1"


rule compress:
    input:
        program=POLYSHEAR,
        packing=f"{RESULTS}/{{sample}}/deposit.h5",
    output:
        f"{RESULTS}/{{sample}}/compress.h5",
    params:
        flags=compress_flags,
    log:
        f"{LOGS}/{{sample}}/compress.log",
    benchmark:
        f"{BENCHMARKS}/{{sample}}/compress.tsv"
    threads: config["threads"]
    conda:
        "../envs/polyshear.yaml"
    shell:
        "{input.program} compress -i {input.packing} -o {output} {params.flags} --threads {threads} > {log} 2>&1"


rule shear:
    input:
        program=POLYSHEAR,
        packing=f"{RESULTS}/{{sample}}/compress.h5",
    output:
        f"{RESULTS}/{{sample}}/shear.h5",
    params:
        flags=shear_flags,
    log:
        f"{LOGS}/{{sample}}/shear.log",
    benchmark:
        f"{BENCHMARKS}/{{sample}}/shear.tsv"
    threads: config["threads"]
    conda:
        "../envs/polyshear.yaml"
    shell:
        "{input.program} shear -i {input.packing} -o {output} {params.flags} --threads {threads} > {log} 2>&1"


rule protocol_all:
    input:
        expand(f"{RESULTS}/{{sample}}/shear.h5", sample=SAMPLES),
