# Figures of the shear series (paper figures 4, 5, 7; every replica, drawn as the
# mean and spread of each sample) and of the snapshot analysis (12, 13), every
# sample on one plot.


rule series_figure:
    input:
        expand(f"{RESULTS}/{{sample}}/shear.h5", sample=RUNS),
    output:
        png=f"{RESULTS}/figures/{{figure}}.png",
        pdf=f"{RESULTS}/figures/{{figure}}.pdf",
    wildcard_constraints:
        figure="fig04|fig05|fig07",
    params:
        samples=RUNS,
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


# the contact-class figures (16-18, 20, 21) are the polyhedra sample's: drawn only
# when S1 is one of the study's samples
CLASS_SAMPLES = [sample for sample in SAMPLES if sample in POLYHEDRON_SAMPLES]
CLASS_FIGURES = ["fig16", "fig17", "fig18", "fig20", "fig21"] if CLASS_SAMPLES else []


rule figures_all:
    input:
        expand(f"{RESULTS}/figures/{{figure}}.{{ext}}", figure=["fig04", "fig05", "fig06", "fig07", "fig08", "fig11", "fig12", "fig13", "fig15"] + CLASS_FIGURES, ext=["png", "pdf"]),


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


# Figures 6 (stress-dilatancy), 8 (P(c)), 11 (polar plots) and 15 (force pdfs), from
# the tables of protocol.smk, every sample on one plot.


rule stress_dilatancy_figure:
    input:
        expand(f"{RESULTS}/tables/{{sample}}_series.csv", sample=SAMPLES),
    output:
        png=f"{RESULTS}/figures/{{figure}}.png",
        pdf=f"{RESULTS}/figures/{{figure}}.pdf",
    wildcard_constraints:
        figure="fig06",
    params:
        samples=SAMPLES,
        # half-width in eps_q of the least-squares window for sin psi = d eps_p/d eps_q
        window=0.02,
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/{{figure}}.log",
    benchmark:
        f"{BENCHMARKS}/{{figure}}.tsv"
    threads: 1
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/fig06_stress_dilatancy.py"


rule connectivity_figure:
    input:
        expand(f"{RESULTS}/tables/{{sample}}_connectivity.csv", sample=SAMPLES),
    output:
        png=f"{RESULTS}/figures/{{figure}}.png",
        pdf=f"{RESULTS}/figures/{{figure}}.pdf",
    wildcard_constraints:
        figure="fig08",
    params:
        samples=SAMPLES,
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/{{figure}}.log",
    benchmark:
        f"{BENCHMARKS}/{{figure}}.tsv"
    threads: 1
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/fig08_connectivity.py"


rule polar_figure:
    input:
        angular=expand(f"{RESULTS}/tables/{{sample}}_angular.csv", sample=SAMPLES),
        snapshots=expand(f"{RESULTS}/tables/{{sample}}_snapshots.csv", sample=SAMPLES),
    output:
        png=f"{RESULTS}/figures/{{figure}}.png",
        pdf=f"{RESULTS}/figures/{{figure}}.pdf",
    wildcard_constraints:
        figure="fig11",
    params:
        samples=SAMPLES,
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/{{figure}}.log",
    benchmark:
        f"{BENCHMARKS}/{{figure}}.tsv"
    threads: 1
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/fig11_polar.py"


rule force_pdf_figure:
    input:
        force_pdf=expand(f"{RESULTS}/tables/{{sample}}_force_pdf.csv", sample=SAMPLES),
        snapshots=expand(f"{RESULTS}/tables/{{sample}}_snapshots.csv", sample=SAMPLES),
    output:
        png=f"{RESULTS}/figures/{{figure}}.png",
        pdf=f"{RESULTS}/figures/{{figure}}.pdf",
    wildcard_constraints:
        figure="fig15",
    params:
        samples=SAMPLES,
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/{{figure}}.log",
    benchmark:
        f"{BENCHMARKS}/{{figure}}.tsv"
    threads: 1
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/fig15_force_pdf.py"


# Figures 16, 17, 18, 21 (contact classes against eps_q) and 20 (per-class force pdfs),
# from the analysis tables of the polyhedra sample.


rule class_figure:
    input:
        expand(f"{RESULTS}/tables/{{sample}}_snapshots.csv", sample=CLASS_SAMPLES),
    output:
        png=f"{RESULTS}/figures/{{figure}}.png",
        pdf=f"{RESULTS}/figures/{{figure}}.pdf",
    wildcard_constraints:
        figure="fig16|fig17|fig18|fig21",
    params:
        samples=CLASS_SAMPLES,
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
        "../scripts/class_figures.py"


rule class_pdf_figure:
    input:
        expand(f"{RESULTS}/tables/{{sample}}_force_pdf.csv", sample=CLASS_SAMPLES),
    output:
        png=f"{RESULTS}/figures/{{figure}}.png",
        pdf=f"{RESULTS}/figures/{{figure}}.pdf",
    wildcard_constraints:
        figure="fig20",
    params:
        samples=CLASS_SAMPLES,
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/{{figure}}.log",
    benchmark:
        f"{BENCHMARKS}/{{figure}}.tsv"
    threads: 1
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/fig20_class_pdf.py"
