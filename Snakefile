# polyshear: the study of Azema, Radjai & Saussine (2009) from one config.
#   snakemake -c all                                # default study, config/config.yaml
#   snakemake -c all --configfile config/smoke.yaml # any other config
# config/config.yaml unless --configfile names another; never a merge of the two, so
# a study is exactly what its one file says (plus the schema's defaults)
if not workflow.overwrite_configfiles:

    configfile: "config/config.yaml"



include: "workflow/rules/common.smk"
include: "workflow/rules/build.smk"
include: "workflow/rules/shapes.smk"
include: "workflow/rules/protocol.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/renderings.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/tradeoff.smk"
include: "workflow/rules/extremes.smk"


rule all:
    input:
        rules.shapes_all.input,
        rules.protocol_all.input,
        rules.figures_all.input,
        rules.renderings_all.input,
        rules.tables_all.input,
        rules.report.output,
        rules.tradeoff_all.input if config["tradeoff"]["enabled"] else [],
        rules.extremes_all.input,
    default_target: True
