"""Checks rig templates against the rig template JSON Schema (configs/rig.schema.json) with
Debian's python3-jsonschema, the validator editors use for completion.

usage: check_rig_schema.py SCHEMA PATH...

A PATH that is a folder stands for every rig template in it: its *.json files other than guides
files (*.guides.json) and schemas (*.schema.json); a folder without one is an error. Prints one line
per template and exits 1 when any template does not match, 2 for bad arguments, and 77 (which CTest
counts as skipped) when python3-jsonschema is not installed.
"""

import json
import pathlib
import sys

try:
    import jsonschema
except ImportError:
    print("python3-jsonschema is not installed: the rig templates are not checked against the "
          "schema (apt-get install python3-jsonschema)")
    sys.exit(77)


def templates_in(path):
    if not path.is_dir():
        return [path]
    found = sorted(p for p in path.glob("*.json")
                   if not p.name.endswith((".guides.json", ".schema.json")))
    if not found:
        raise SystemExit(f"{path}: no rig templates (*.json) to check")
    return found


def main(argv):
    if len(argv) < 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    schema_path = pathlib.Path(argv[1])
    schema = json.loads(schema_path.read_text(encoding="utf-8"))
    validator_class = jsonschema.validators.validator_for(schema)
    validator_class.check_schema(schema)
    validator = validator_class(schema)
    failures = 0
    for template in (t for arg in argv[2:] for t in templates_in(pathlib.Path(arg))):
        errors = sorted(validator.iter_errors(json.loads(template.read_text(encoding="utf-8"))),
                        key=lambda e: list(e.absolute_path))
        if not errors:
            print(f"{template}: matches {schema_path.name}")
            continue
        failures += 1
        for error in errors:
            where = "/" + "/".join(str(p) for p in error.absolute_path)
            print(f"{template}: does not match {schema_path.name} at {where}: {error.message}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
