# Figures of the shear series, every sample on one plot (paper figures 4, 5, 7).


rule series_figure:
    input:
        expand(f"{RESULTS}/{{sample}}/shear.h5", sample=SAMPLES),
    output:
        png=f"{RESULTS}/figures/{{figure}}.png",
        pdf=f"{RESULTS}/figures/{{figure}}.pdf",
    wildcard_constraints:
        figure="fig04|fig05|fig07",
    params:
        samples=SAMPLES,
        figure=lambda wildcards: wildcards.figure,
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/{{figure}}.log",
    benchmark:
        f"{BENCHMARKS}/{{figure}}.tsv"
    threads: 1
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/series_figures.py"


rule figures_all:
    input:
        expand(f"{RESULTS}/figures/{{figure}}.{{ext}}", figure=["fig04", "fig05", "fig07"], ext=["png", "pdf"]),
