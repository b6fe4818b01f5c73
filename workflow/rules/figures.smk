# Figures of the shear series (paper figures 4, 5, 7) and of the snapshot analysis
# (12, 13), every sample on one plot.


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
        expand(f"{RESULTS}/figures/{{figure}}.{{ext}}", figure=["fig04", "fig05", "fig07", "fig12", "fig13"], ext=["png", "pdf"]),


rule anisotropy_figure:
    input:
        expand(f"{RESULTS}/tables/{{sample}}_snapshots.csv", sample=SAMPLES),
    output:
        png=f"{RESULTS}/figures/{{figure}}.png",
        pdf=f"{RESULTS}/figures/{{figure}}.pdf",
    wildcard_constraints:
        figure="fig12|fig13",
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
        "../scripts/anisotropy_figures.py"
