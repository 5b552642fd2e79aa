"""Validates TOML sweep specifications against schemas/sweep.schema.json.

Each file is read with tomllib, converted to JSON (so that only JSON values
reach the schema: a TOML date or a non-finite number is already a rejection),
and validated with a JSON Schema 2020-12 validator. The schema itself is
checked against the 2020-12 meta-schema first.

Usage: schema_check.py SCHEMA.json SPEC.toml...
Exit status: 0 every specification is valid; 1 some are not; 2 bad usage,
unreadable files, or an invalid schema.
"""
import json
import sys
import tomllib

from jsonschema import Draft202012Validator
from jsonschema.exceptions import SchemaError


def as_json(spec):
    def refuse(value):
        raise TypeError(f"{type(value).__name__} {value!r} has no JSON form")
    return json.loads(json.dumps(spec, allow_nan=False, default=refuse))


def problems(validator, path):
    with open(path, "rb") as f:
        spec = tomllib.load(f)
    try:
        document = as_json(spec)
    except (TypeError, ValueError) as e:
        return [f"not representable in JSON: {e}"]
    return [f"{'.'.join(map(str, e.absolute_path)) or '(root)'}: {e.message}" for e in validator.iter_errors(document)]


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        with open(argv[1], encoding="utf-8") as f:
            schema = json.load(f)
        Draft202012Validator.check_schema(schema)
    except (OSError, ValueError, SchemaError) as e:
        print(f"{argv[1]}: unusable schema: {e}", file=sys.stderr)
        return 2
    validator = Draft202012Validator(schema)
    status = 0
    for path in argv[2:]:
        try:
            found = problems(validator, path)
        except (OSError, tomllib.TOMLDecodeError) as e:
            print(f"{path}: cannot read: {e}", file=sys.stderr)
            return 2
        for problem in found:
            print(f"{path}: {problem}")
        status = status or (1 if found else 0)
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv))
