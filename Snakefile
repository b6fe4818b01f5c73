# polyshear: the study of Azema, Radjai & Saussine (2009) from one config.
#   snakemake -c all                                # default study, config/config.yaml
#   snakemake -c all --configfile config/smoke.yaml # any other config
configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/build.smk"
include: "workflow/rules/shapes.smk"


rule all:
    input:
        rules.shapes_all.input,
    default_target: True
