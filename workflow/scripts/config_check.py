"""Validates a study config against the JSON schema with one clear line per problem.

Each line names the key (dotted path), the value found, and what is allowed, with the
key's description from the schema, so a typo or an out-of-range value is fixed at once.
"""
import difflib

import jsonschema
import yaml


class ConfigError(ValueError):
    pass


def resolve(schema, node):
    """A schema node with its local "$ref" (a "#/..." pointer into the same schema)
    followed; the node's own description, when it has one, kept over the target's."""
    reference = node.get("$ref")
    if reference is None:
        return node
    target = schema
    for key in reference.removeprefix("#/").split("/"):
        target = target[key]
    return {**target, **{key: value for key, value in node.items() if key != "$ref"}}


def _schema_at(schema, path):
    node = schema
    for key in path:
        if isinstance(key, int):
            node = node.get("items", {})
        else:
            node = node.get("properties", {}).get(key, {})
        node = resolve(schema, node)
    return node


def _describe(error, schema):
    path = list(error.absolute_path)
    key = ".".join(str(part) for part in path) or "(top level)"
    node = _schema_at(schema, path)
    about = node.get("description") or _schema_at(schema, path[:-1]).get("description", "")
    about = f" ({about.strip()})" if about else ""
    rule, limit = error.validator, error.validator_value
    value = error.instance
    if rule == "additionalProperties":
        allowed = sorted(error.schema.get("properties", {}))
        unknown = sorted(set(value) - set(allowed))
        hints = []
        for name in unknown:
            close = difflib.get_close_matches(name, allowed, n=1)
            hints.append(f"'{name}'" + (f" (did you mean '{close[0]}'?)" if close else ""))
        where = f"in '{key}'" if path else "at the top level"
        return f"unknown key {', '.join(hints)} {where}; allowed keys: {', '.join(allowed)}"
    if rule == "required":
        return f"{error.message} ({key})"
    messages = {
        "minimum": f"must be >= {limit}",
        "maximum": f"must be <= {limit}",
        "exclusiveMinimum": f"must be > {limit}",
        "exclusiveMaximum": f"must be < {limit}",
        "type": f"must be of type {limit}",
        "enum": f"must be one of {limit}",
        "minItems": f"must have at least {limit} items",
        "maxItems": f"must have at most {limit} items",
        "pattern": f"must match {limit}",
        "minLength": f"must have at least {limit} characters",
        "uniqueItems": "must not repeat a value",
    }
    rule_text = messages.get(rule, error.message)
    return f"{key} = {value!r}: {rule_text}{about}"


def _with_default(config, schema, section, key):
    """config[section][key], or the schema's default when the config leaves it out."""
    value = config.get(section, {}).get(key) if isinstance(config.get(section), dict) else None
    if value is None:
        value = _schema_at(schema, [section, key]).get("default")
    return value


def _cross_checks(config, schema):
    """Constraints between keys, which the schema cannot express (a key the config
    leaves out counts with its schema default)."""
    problems = []
    shapes = config.get("shapes", {})
    low, high = shapes.get("min_vertices", 8), shapes.get("max_vertices", 37)
    mean = shapes.get("mean_vertices", 19.5)
    if isinstance(low, int) and isinstance(high, int) and low > high:
        problems.append(f"shapes.min_vertices = {low} exceeds shapes.max_vertices = {high}")
    elif isinstance(mean, (int, float)) and not low <= mean <= high:
        problems.append(f"shapes.mean_vertices = {mean}: must lie in [{low}, {high}] (min_vertices..max_vertices)")
    for name in ("elongation", "flatness"):
        bounds = shapes.get(name)
        if isinstance(bounds, list) and len(bounds) == 2 and all(isinstance(b, (int, float)) for b in bounds):
            if bounds[0] > bounds[1]:
                problems.append(f"shapes.{name} = {bounds}: [min, max] with min <= max")
    deposit = config.get("deposit", {})
    diameters = _with_default(config, schema, "deposit", "diameters")
    fractions = _with_default(config, schema, "deposit", "fractions")
    if isinstance(diameters, list) and isinstance(fractions, list):
        if len(diameters) != len(fractions):
            problems.append(f"deposit.fractions has {len(fractions)} entries but deposit.diameters has {len(diameters)}")
        elif all(isinstance(f, (int, float)) for f in fractions) and abs(sum(fractions) - 1) > 1e-9:
            problems.append(f"deposit.fractions = {fractions}: must sum to 1 (they sum to {sum(fractions):g})")
    max_strain = _with_default(config, schema, "shear", "max_strain")
    snapshots = _with_default(config, schema, "shear", "snapshots")
    beyond = [s for s in snapshots or [] if isinstance(s, (int, float)) and s > max_strain]
    if beyond and isinstance(max_strain, (int, float)):
        problems.append(f"shear.snapshots {beyond} lie beyond shear.max_strain = {max_strain}: the shear would end "
                        "without them; raise max_strain or drop them")
    low, high = deposit.get("initial_solid_fraction", 0.25), deposit.get("target_solid_fraction", 0.6)
    if isinstance(low, (int, float)) and isinstance(high, (int, float)) and low >= high:
        problems.append(f"deposit.initial_solid_fraction = {low} must be below deposit.target_solid_fraction = {high}")
    samples = config.get("samples", {})
    for name, sample in samples.items() if isinstance(samples, dict) else []:
        low = sample.get("initial_solid_fraction") if isinstance(sample, dict) else None
        if isinstance(low, (int, float)) and isinstance(high, (int, float)) and low >= high:
            problems.append(
                f"samples.{name}.initial_solid_fraction = {low} must be below deposit.target_solid_fraction = {high}"
            )
    if isinstance(samples, dict) and not any(
        sample.get("enabled", True) for sample in (samples.get(n, {}) for n in ("S1", "S2")) if isinstance(sample, dict)
    ):
        problems.append("samples: S1 and S2 are both disabled (enabled: false); enable at least one")
    return problems


def _tradeoff_checks(tradeoff, schema):
    """Every sample size the particles knob asks for must be one the deposit accepts
    (the sizes and factors the config leaves out are the schema's defaults), and the
    knobs cannot run on more seeds than there are."""
    about = schema["properties"]["tradeoff"]["properties"]
    factors = tradeoff.get("knobs", {}).get("particles", about["knobs"]["properties"]["particles"]["default"])
    sizes = {name: node["default"] for name, node in about["particles"]["properties"].items()}
    sizes.update(tradeoff.get("particles", {}))
    problems = []
    seeds = tradeoff.get("seeds", about["seeds"]["default"])
    if tradeoff.get("knob_seeds", 1) > len(seeds):
        problems.append(f"tradeoff.knob_seeds: {tradeoff['knob_seeds']} is more than the {len(seeds)} tradeoff.seeds")
    for name, base in sizes.items():
        for factor in factors:
            if scaled_size(base, factor) < 10:
                problems.append(f"tradeoff.knobs.particles: {factor} x tradeoff.particles.{name} = {base} gives "
                                f"{scaled_size(base, factor)} particles; at least 10")
    return problems


def scaled_size(base, factor):
    """The sample size of a particles-knob run: the factor times the trade study's size."""
    return int(round(base * factor))


def preset_physics(config, explicit_physics):
    """{preset name: the physics a study gets with physics_preset: NAME}. config is
    validated (its physics holds the schema's defaults and the config's own keys);
    the preset is laid over the defaults and the keys the config wrote under physics
    (explicit_physics, read before validation) win over the preset."""
    base = config["physics"]
    return {name: {**base, **preset, **explicit_physics} for name, preset in config["tradeoff"]["presets"].items()}


def config_problems(config, schema_path):
    with open(schema_path) as handle:
        schema = yaml.safe_load(handle)
    validator = jsonschema.Draft7Validator(schema)
    problems = [_describe(e, schema) for e in sorted(validator.iter_errors(config), key=lambda e: list(e.path))]
    if not problems:
        problems = _cross_checks(config, schema) + _tradeoff_checks(config.get("tradeoff", {}), schema)
    return problems


def check_config(config, schema_path):
    problems = config_problems(config, schema_path)
    if problems:
        raise ConfigError("invalid config:\n  " + "\n  ".join(problems))
