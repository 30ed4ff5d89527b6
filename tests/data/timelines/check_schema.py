"""Validates timeline files against the timeline JSON Schema (2020-12) with python3-jsonschema.

Usage: check_schema.py SCHEMA FILE...   Prints one tab-separated line per file:
  OK <file> | INVALID <file> <pointer>: <message> | UNREADABLE <file> <reason>
Exits 1 if the schema itself is not a valid 2020-12 schema. Reading is as strict as bulbfarm's: UTF-8 only,
no NaN/Infinity literals, no duplicate keys.
"""
import json
import sys

from jsonschema import Draft202012Validator


def no_constants(name):
    raise ValueError(f"{name} is not JSON")


def no_duplicates(pairs):
    seen = {}
    for key, value in pairs:
        if key in seen:
            raise ValueError(f"duplicate key {key!r}")
        seen[key] = value
    return seen


def main():
    with open(sys.argv[1], encoding="utf-8") as f:
        schema = json.load(f)
    try:
        Draft202012Validator.check_schema(schema)
    except Exception as e:  # noqa: BLE001 - any schema error is fatal
        print(f"BAD SCHEMA\t{e}")
        return 1
    validator = Draft202012Validator(schema)
    for path in sys.argv[2:]:
        try:
            with open(path, encoding="utf-8") as f:
                doc = json.load(f, parse_constant=no_constants, object_pairs_hook=no_duplicates)
        except (UnicodeDecodeError, ValueError) as e:
            print(f"UNREADABLE\t{path}\t{e}".replace("\n", " "))
            continue
        errors = sorted(validator.iter_errors(doc), key=lambda e: list(map(str, e.absolute_path)))
        if errors:
            first = errors[0]
            pointer = "".join("/" + str(p) for p in first.absolute_path)
            print(f"INVALID\t{path}\t{pointer}: {first.message}".replace("\n", " "))
        else:
            print(f"OK\t{path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
