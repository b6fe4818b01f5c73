# Figures rendered from the simulation's own geometry and contacts (paper 1, 3, 14,
# 19), and the ParaView export of every snapshot. Figures 1 and 19 are the polyhedra
# sample's (CLASS_SAMPLES, figures.smk): drawn only when S1 is one of the samples
# (figure 1 from the first of them).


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


rule class_force_map_figure:
    input:
        expand(f"{RESULTS}/{{sample}}/shear.h5", sample=CLASS_SAMPLES),
    output:
        png=f"{RESULTS}/figures/fig19.png",
        pdf=f"{RESULTS}/figures/fig19.pdf",
    params:
        samples=CLASS_SAMPLES,
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/fig19.log",
    benchmark:
        f"{BENCHMARKS}/fig19.tsv"
    threads: 1
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/fig19_class_force_map.py"


# the world vertices of every particle at the last snapshot, for figure 1
rule vertices_table:
    input:
        **PROGRAM_INPUTS,
        shear=f"{RESULTS}/{{sample}}/shear.h5",
    output:
        f"{RESULTS}/tables/{{sample}}_vertices.csv",
    params:
        program=POLYSHEAR,
    log:
        f"{LOGS}/{{sample}}/vertices_table.log",
    benchmark:
        f"{BENCHMARKS}/{{sample}}/vertices_table.tsv"
    threads: 1
    conda:
        "../envs/polyshear.yaml"
    shell:
        "{params.program} export {input.shear} --snapshot -1 --vertices {output} > {log} 2>&1"


rule contact_types_figure:
    input:
        shear=expand(f"{RESULTS}/{{sample}}/shear.h5", sample=CLASS_SAMPLES[:1]),
        vertices=expand(f"{RESULTS}/tables/{{sample}}_vertices.csv", sample=CLASS_SAMPLES[:1]),
    output:
        png=f"{RESULTS}/figures/fig01.png",
        pdf=f"{RESULTS}/figures/fig01.pdf",
    params:
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/fig01.log",
    benchmark:
        f"{BENCHMARKS}/fig01.tsv"
    threads: 1
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/fig01_contact_types.py"


# every snapshot as ParaView files: particles, force chains (f_n, class), the box,
# each with its .pvd time index (polyshear export-vtk, docs/file-formats.md)
rule paraview_export:
    input:
        **PROGRAM_INPUTS,
        shear=f"{RESULTS}/{{sample}}/shear.h5",
    output:
        directory(f"{RESULTS}/{{sample}}/paraview"),
    params:
        program=POLYSHEAR,
    log:
        f"{LOGS}/{{sample}}/paraview_export.log",
    benchmark:
        f"{BENCHMARKS}/{{sample}}/paraview_export.tsv"
    threads: 1
    conda:
        "../envs/polyshear.yaml"
    shell:
        "{params.program} export-vtk {input.shear} --out {output} > {log} 2>&1"


rule renderings_all:
    input:
        expand(f"{RESULTS}/figures/{{figure}}.{{ext}}",
               figure=["fig03", "fig14"] + (["fig01", "fig19"] if CLASS_SAMPLES else []), ext=["png", "pdf"]),
        expand(f"{RESULTS}/{{sample}}/paraview", sample=SAMPLES),
