"""The runs of the speed/accuracy trade study and the rows of its table, from a
validated config: each knob value of each sample, one knob at a time around the
study's settings, the reference on every seed and each physics preset.

A run is named by the settings it changes (sorted), so that two rows with the same
settings (a knob at its default value, the balanced preset) share one run."""
from config_check import scaled_size

REFERENCE = "reference"
DEFAULT = "default"
PRESET = "preset"
# knobs a sphere sample does not have
POLYHEDRON_KNOBS = ["face_points"]


def run_name(changes):
    return "_".join(f"{key}={value}" for key, value in sorted(changes.items())) or DEFAULT


def keep_wall_stress_cap(settings, default):
    """A variant with a longer step than the default's, and the default's wall speed
    limit, gets that limit scaled with its step: a stress-driven wall can exert at most
    m v_lim / (dt A), and the programs refuse a run whose cap falls below sigma0."""
    longer = settings["dt"] > default["dt"]
    if longer and settings["wall_speed_limit"] == default["wall_speed_limit"]:
        scaled = default["wall_speed_limit"] * settings["dt"] / default["dt"]
        return {**settings, "wall_speed_limit": float(f"{scaled:.12g}")}
    return settings


class TradeoffRuns:
    def __init__(self, config, preset_physics, samples, polyhedron_samples):
        """preset_physics: {preset: its whole physics}, as config_check.preset_physics gives."""
        self.config, self.tradeoff = config, config["tradeoff"]
        self.preset_physics = preset_physics
        self.polyhedron_samples = polyhedron_samples
        self.rows = [row for sample in samples for row in self._sample_rows(sample)]
        self._changes = {(row["sample"], row["run"]): row["changes"] for row in self.rows}

    def default(self, sample):
        """The settings every variant of a sample changes: the study's physics and wall
        speed at the trade study's sample size."""
        return {**self.config["physics"], "velocity": self.config["shear"]["velocity"],
                "particles": self.tradeoff["particles"][sample]}

    def _row(self, sample, knob, value, seed, settings):
        default = self.default(sample)
        settings = keep_wall_stress_cap(settings, default)
        changes = {key: settings[key] for key in default if settings[key] != default[key]}
        return dict(sample=sample, knob=knob, value=value, seed=seed, run=run_name(changes), changes=changes)

    def _sample_rows(self, sample):
        """The reference on every seed, the default settings that the knobs vary, each
        knob value (the particles knob on every seed, the others on the first
        knob_seeds), each preset; all but the reference and the particles knob on the
        first knob_seeds seeds."""
        default, seeds = self.default(sample), self.tradeoff["seeds"]
        knob_seeds = seeds[:self.tradeoff["knob_seeds"]]
        rows = [self._row(sample, REFERENCE, "", seed, {**default, **self.tradeoff["reference"]}) for seed in seeds]
        rows += [self._row(sample, DEFAULT, "", seed, default) for seed in knob_seeds]
        for knob, values in self.tradeoff["knobs"].items():
            if knob in POLYHEDRON_KNOBS and sample not in self.polyhedron_samples:
                continue
            for value in values:
                if knob == "particles":
                    size = scaled_size(default["particles"], value)
                    rows += [self._row(sample, knob, size, seed, {**default, knob: size}) for seed in seeds]
                else:
                    rows += [self._row(sample, knob, value, seed, {**default, knob: value}) for seed in knob_seeds]
        for name, physics in self.preset_physics.items():
            rows += [self._row(sample, PRESET, name, seed, {**default, **physics}) for seed in knob_seeds]
        return rows

    def run_names(self):
        return sorted({row["run"] for row in self.rows})

    def settings(self, sample, run):
        return {**self.default(sample), **self._changes[(sample, run)]}

    def physics(self, sample, run):
        settings = self.settings(sample, run)
        return {key: settings[key] for key in self.config["physics"]}

    def shear(self, sample, run):
        """A run's shear keys: its wall speed, and the trade study's strain and series."""
        strain = self.tradeoff["max_strain"]
        return dict(velocity=self.settings(sample, run)["velocity"], max_strain=strain, snapshots=[strain],
                    series_every=self.tradeoff["series_every"])

    def particles(self, sample, run):
        return self.settings(sample, run)["particles"]

    def files(self, pattern):
        """pattern formatted for each row of the table, in row order."""
        return [pattern.format(**row) for row in self.rows]

    def identities(self):
        """[sample, knob, value, seed] of each row, in row order."""
        return [[row["sample"], row["knob"], row["value"], row["seed"]] for row in self.rows]
