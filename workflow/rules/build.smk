# The program is built by the workflow itself, so a fresh clone needs only `snakemake`.


rule build:
    input:
        "CMakeLists.txt",
        "tools/version.cmake",
        sources=glob.glob("src/**/*.[ch]pp", recursive=True),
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
        "(cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release"
        " && cmake --build build --target polyshear -j {threads}"
        " && touch {output}) > {log} 2>&1"
