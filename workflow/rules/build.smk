# The program is built by the workflow itself, so a fresh clone needs only `snakemake`.
#
# It is built (or brought up to date: an incremental build, a no-op when nothing
# changed) by onstart, after the plan is made and before any job runs, into
# build/polyshear; its log is results/<study>/logs/build.log. It is not a rule on
# purpose: the stages must not rerun when the program is rebuilt (PHYSICS_VERSION
# reruns them, common.smk), and in Snakemake 7 a planned job hides the reasons of
# every job below it that takes its output as an ancient input (a changed knob,
# --forceall), so a build rule would either rerun the study or hide its changes.


onstart:
    os.makedirs(LOGS, exist_ok=True)
    print(f"building {POLYSHEAR} (log: {LOGS}/build.log)")
    shell(
        "(cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release"
        f" && cmake --build build --target polyshear -j {min(workflow.cores, os.cpu_count())}) > {LOGS}/build.log 2>&1"
        f" || (echo 'the build failed: see {LOGS}/build.log' >&2; exit 1)"
    )
