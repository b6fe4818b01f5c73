# Figures rendered from the simulation's own geometry and contacts (paper 3, 14).


rule packing_figure:
    input:
        expand(f"{RESULTS}/{{sample}}/compress.h5", sample=SAMPLES),
    output:
        png=f"{RESULTS}/figures/fig03.png",
        pdf=f"{RESULTS}/figures/fig03.pdf",
    params:
        samples=SAMPLES,
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/fig03.log",
    benchmark:
        f"{BENCHMARKS}/fig03.tsv"
    threads: 1
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/fig03_packing.py"


rule force_map_figure:
    input:
        expand(f"{RESULTS}/{{sample}}/shear.h5", sample=SAMPLES),
    output:
        png=f"{RESULTS}/figures/fig14.png",
        pdf=f"{RESULTS}/figures/fig14.pdf",
    params:
        samples=SAMPLES,
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/fig14.log",
    benchmark:
        f"{BENCHMARKS}/fig14.tsv"
    threads: 1
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/fig14_force_map.py"


rule renderings_all:
    input:
        expand(f"{RESULTS}/figures/{{figure}}.{{ext}}", figure=["fig03", "fig14"], ext=["png", "pdf"]),
