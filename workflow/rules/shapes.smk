# Stage 1: the shape library, its statistics table and figures (paper figure 2).

SHAPES = config["shapes"]


def shapes_source_flags(wildcards):
    if SHAPES["import"]:
        return "--import " + " ".join(shlex.quote(path) for path in SHAPES["import"])
    return (
        f"--count {SHAPES['count']} --seed {config['seed']}"
        f" --min-vertices {SHAPES['min_vertices']} --max-vertices {SHAPES['max_vertices']}"
        f" --mean-vertices {SHAPES['mean_vertices']}"
        f" --elongation {SHAPES['elongation'][0]} {SHAPES['elongation'][1]}"
        f" --flatness {SHAPES['flatness'][0]} {SHAPES['flatness'][1]}"
        f" --jitter {SHAPES['radial_jitter']} --min-face-angle {SHAPES['min_face_angle_deg']}"
    )


rule shapes:
    input:
        program=POLYSHEAR,
        meshes=SHAPES["import"],
    output:
        library=f"{RESULTS}/shapes.h5",
        stats=f"{RESULTS}/tables/shapes.csv",
    params:
        source=shapes_source_flags,
    log:
        f"{LOGS}/shapes.log",
    benchmark:
        f"{BENCHMARKS}/shapes.tsv"
    threads: config["threads"]
    shell:
        "{input.program} shapes {params.source} --threads {threads}"
        " -o {output.library} --stats {output.stats}"
        " --provenance-config {PROVENANCE_CONFIG} > {log} 2>&1"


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
    shell:
        "{PYTHON} {SCRIPTS}/shape_statistics.py {input}"
        " --summary {output.summary} --histograms {output.histograms} > {log} 2>&1"


rule fig02:
    input:
        f"{RESULTS}/shapes.h5",
    output:
        png=f"{RESULTS}/figures/fig02.png",
        pdf=f"{RESULTS}/figures/fig02.pdf",
    params:
        count=config["figures"]["gallery_shapes"],
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/fig02.log",
    benchmark:
        f"{BENCHMARKS}/fig02.tsv"
    threads: 1
    shell:
        "{PYTHON} {SCRIPTS}/fig02_gallery.py {input} --count {params.count} --dpi {params.dpi}"
        " --output {output.png} --output {output.pdf} > {log} 2>&1"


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
    shell:
        "{PYTHON} {SCRIPTS}/shape_library_figure.py {input} --dpi {params.dpi}"
        " --output {output.png} --output {output.pdf} > {log} 2>&1"


rule shapes_all:
    input:
        rules.shapes.output,
        rules.shape_statistics.output,
        rules.fig02.output,
        rules.shape_library_figure.output,
