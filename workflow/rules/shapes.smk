# Stage 1: the shape library, its statistics table and figures (paper figure 2).

rule shapes:
    input:
        **PROGRAM_INPUTS,
        meshes=SHAPES["import"],
    output:
        library=f"{RESULTS}/shapes.h5",
        stats=f"{RESULTS}/tables/shapes.csv",
    params:
        program=POLYSHEAR,
        source=shapes_source_flags,
    log:
        f"{LOGS}/shapes.log",
    benchmark:
        f"{BENCHMARKS}/shapes.tsv"
    threads: 1  # generation takes well under a second per 1000 shapes
    conda:
        "../envs/polyshear.yaml"
    shell:
        "{params.program} shapes {params.source}"
        " -o {output.library} --stats {output.stats}"
        " > {log} 2>&1"


rule shape_statistics:
    input:
        f"{RESULTS}/tables/shapes.csv",
    output:
        summary=f"{RESULTS}/tables/shape_statistics.csv",
        histograms=f"{RESULTS}/tables/shape_histograms.csv",
    log:
        f"{LOGS}/shape_statistics.log",
    benchmark:
        f"{BENCHMARKS}/shape_statistics.tsv"
    threads: 1
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/shape_statistics.py"


rule fig02:
    input:
        f"{RESULTS}/shapes.h5",
    output:
        png=f"{RESULTS}/figures/fig02.png",
        pdf=f"{RESULTS}/figures/fig02.pdf",
    params:
        grains=config["figures"]["gallery_shapes"],
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/fig02.log",
    benchmark:
        f"{BENCHMARKS}/fig02.tsv"
    threads: 1
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/fig02_gallery.py"


rule shape_library_figure:
    input:
        f"{RESULTS}/tables/shapes.csv",
    output:
        png=f"{RESULTS}/figures/shape_library.png",
        pdf=f"{RESULTS}/figures/shape_library.pdf",
    params:
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/shape_library_figure.log",
    benchmark:
        f"{BENCHMARKS}/shape_library_figure.tsv"
    threads: 1
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/shape_library_figure.py"


rule shapes_all:
    input:
        rules.shapes.output,
        rules.shape_statistics.output,
        rules.fig02.output,
        rules.shape_library_figure.output,
