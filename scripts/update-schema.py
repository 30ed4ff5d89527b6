#!/usr/bin/python3
"""Writes the formula library's part of timelines/schema/timeline.schema.json ($defs fractal_types and
fractal) from `bulbfarm formulas --schema`, so that the schema follows the registry. The test
TimelineSchema.FractalDefsAreTheRegistrys fails when this has not been run after a formula changed.

  scripts/update-schema.py [--bulbfarm PATH]
"""
import json
import os
import subprocess
import sys

repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
bulbfarm = sys.argv[2] if len(sys.argv) > 2 and sys.argv[1] == "--bulbfarm" else os.path.join(repo, "build", "app", "bulbfarm")
path = os.path.join(repo, "timelines", "schema", "timeline.schema.json")
generated = json.loads(subprocess.run([bulbfarm, "formulas", "--schema"], check=True, capture_output=True, text=True).stdout)
schema = json.load(open(path))
schema["$defs"].update(generated)
tmp = path + ".tmp"
with open(tmp, "w") as f:
    json.dump(schema, f, indent=2)
    f.write("\n")
os.replace(tmp, path)
print(f"update-schema.py: wrote $defs {', '.join(generated)} into {path}")
