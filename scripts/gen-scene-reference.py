#!/usr/bin/python3
"""Writes docs/scene-reference.md, the reference of every field of a scene or timeline file, from the JSON
Schema timelines/schema/timeline.schema.json and the formula library (`bulbfarm formulas --json`).

The schema is the single source: its hand-written part carries each field's "description", its "default"
(a JSON value) or "x-default" (a phrase, where the default depends on the scene), and "x-unit". The fractal
part of the schema is generated from the library (scripts/update-schema.py); those fields' defaults, units
and sentences come from `formulas --json`, and the few fields every fractal or hybrid slot has are described
in FRACTAL_COMMON and HYBRID below.

  scripts/gen-scene-reference.py [--bulbfarm PATH]          write docs/scene-reference.md
  scripts/gen-scene-reference.py --check [--bulbfarm PATH]  exit 1, naming what differs, when
      - docs/scene-reference.md is not what this script would write,
      - a field of the schema is missing from docs/scene-reference.md (read back from the file, by a walk
        of the schema that does not share the writer's code),
      - a hand-written field has no description, or neither a default nor an x-default nor is required,
      - the schema's defaults are not the parser's: probe scenes with the fields left out and with every
        default written out must give the same `bulbfarm check` summary and the same pixel hash from
        `bulbfarm render` (a 32x18 frame); where they do not, each default is written out alone to name
        the ones that differ.
The test test_scene_reference (tests/CMakeLists.txt) runs the check. Python's standard library only.
"""
import argparse
import copy
import difflib
import json
import os
import re
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCHEMA = os.path.join(REPO, "timelines", "schema", "timeline.schema.json")
OUT = os.path.join(REPO, "docs", "scene-reference.md")

# The fields every fractal object has (the schema's generated $defs/fractal, first entry). Their defaults
# are per formula (iterations, bailout, bound_radius: listed with each formula) or fixed here; the probes
# of --check hold these against the parser (renderer/shapes/fractal.cpp: parse_common, fractal.h).
FRACTAL_COMMON = {
    "iterations": {"x-default": "the formula's (listed with each formula); a hybrid: the largest of its formulas'",
                   "description": "Iterations of the orbit per distance estimate; deep zooms need more."},
    "bailout": {"x-default": "the formula's (listed with each formula); a hybrid: the largest of its formulas'",
                "description": "The orbit has escaped once |z| passes this."},
    "bound_radius": {"x-default": "the formula's own bound (listed with each formula)", "x-unit": "local units",
                     "description": "The radius of the sphere that rays start on."},
    "julia": {"default": False, "x-default-julia": True,
              "description": "Julia mode: each iteration adds the constant c instead of the point itself "
                             "(formulas that add c; type julia is always in Julia mode)."},
    "c": {"default": [-0.2, 0.6, 0.2], "description": "The Julia constant, used in Julia mode."},
    "interior": {"default": False,
                 "description": "Draw the set from inside: the solid is the set's complement, so a camera inside "
                                "sees the wall of its component (a cave). Formulas that have an interior only "
                                "(see formulas.md), not in Julia mode or a hybrid; docs/interior.md."},
    "interior_iterations": {"default": 256,
                            "description": "How long an interior point's orbit is searched for its cycle; a "
                                           "point with none found by then reads as on the wall."},
    "clip": {"x-default": "none", "x-unit": "local units",
             "description": "A plane that cuts the object: it keeps dot(normal, p) <= offset of its own frame "
                            "(normal [0, 0, 1] and offset 0 by default, the normal need not be unit length). "
                            "With the material's interior_palette the cut face shows the cycles inside."},
    "clip.normal": {"default": [0, 0, 1], "description": "The direction the cut face looks: the object keeps the "
                                                         "side it points away from."},
    "clip.offset": {"default": 0, "x-unit": "local units",
                    "description": "The plane's distance from the object's origin along the normal."},
    "interior_wall": {"default": 0.7,
                      "description": "The attraction rate of the cycle at which the interior wall is drawn: "
                                     "0 is a component's centre, 1 the set's boundary (nearer 1 is slower)."},
}
# A hybrid's own fields and those of each slot of its sequence (fractal.cpp: parse_fractal).
HYBRID = {
    "sequence": {"description": "The formulas the orbit runs in turn, as Mandelbulber2's slots do; each entry "
                                "names its formula and takes that formula's parameters."},
    "repeat_from": {"default": 0, "description": "After the last slot the order goes on from this slot's index."},
    "formula": {"description": "The slot's formula: any formula of the library (not julia or hybrid)."},
    "slot.iterations": {"default": 1,
                        "description": "How many iterations in a row this slot runs each time its turn comes."},
    "start": {"default": 0, "description": "The slot runs only from this iteration on."},
    "stop": {"default": 1073741824, "description": "The slot runs only up to this iteration, inclusive (the "
                                                   "default, 2^30, is every iteration)."},
}
DERIVATIVES = {"log": "analytic, log", "linear": "analytic, linear", "ifs": "analytic, IFS",
               "none": "delta DE (no derivative: forward differences of |z|, four orbits)",
               "pseudo_kleinian": "its own (pseudo-Kleinian)"}
NAMED_TYPES = {"vec3": "[x, y, z]", "color": "colour [r, g, b]", "positive": "number", "length": "length",
               "frame_length": "length", "frame": "integer", "interp": "string", "ease": "ease",
               "value": "value", "object": "object", "light": "object", "track": "object", "key": "object",
               "output": "object", "camera": "object", "transform": "object", "material": "object",
               "render": "object", "zoom": "object", "orbit": "object"}


class Fail(Exception):
    pass


def load(bulbfarm):
    with open(SCHEMA, encoding="utf-8") as f:
        schema = json.load(f)
    try:
        out = subprocess.run([bulbfarm, "formulas", "--json"], check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        raise Fail(f"cannot run '{bulbfarm} formulas --json': {e}")
    formulas = json.loads(out)
    return schema, {f["name"]: f for f in formulas}, [f["name"] for f in formulas]


# ---- the schema, resolved per discriminator (an object's or light's "type", a slot's "formula")

def ref_name(node):
    ref = node.get("$ref", "") if isinstance(node, dict) else ""
    return ref.rsplit("/", 1)[-1] if ref.startswith("#/$defs/") else None


def resolve(schema, node):
    """The node with its $ref merged in (local keywords such as description and default win)."""
    name = ref_name(node)
    if not name:
        return node
    merged = dict(resolve(schema, schema["$defs"][name]))
    merged.update({k: v for k, v in node.items() if k != "$ref"})
    return merged


def if_values(schema, cond):
    """The discriminator values an `if` matches: {key: set of values}."""
    out = {}
    for key, sub in cond.get("properties", {}).items():
        if "const" in sub:
            out[key] = {sub["const"]}
        elif "enum" in sub:
            out[key] = set(sub["enum"])
        elif ref_name(sub):
            out[key] = set(schema["$defs"][ref_name(sub)]["enum"])
    return out


def fields(schema, node, disc=None):
    """[(name, subschema, required)] of an object schema; conditionals are taken for discriminator disc
    (a (key, value) pair) and left out without one."""
    node = resolve(schema, node)
    out = {}
    required = {name: True for name in node.get("required", [])}
    alternatives = [r for b in node.get("oneOf", []) + node.get("anyOf", []) for r in b.get("required", [])]
    for name in alternatives:
        required.setdefault(name, alternatives)  # one of these is required
    for name, sub in node.get("properties", {}).items():
        out[name] = (sub, required.get(name, False))
    for part in node.get("allOf", []):
        if "if" in part:
            if disc is None:
                continue
            values = if_values(schema, part["if"]).get(disc[0])
            if values is None:
                continue
            branch = part.get("then") if disc[1] in values else part.get("else")
            if branch:
                for name, (sub, req) in fields_list(schema, branch, disc):
                    out.setdefault(name, (sub, req))
        else:
            for name, (sub, req) in fields_list(schema, part, disc):
                out.setdefault(name, (sub, req))
    return [(n, s, r) for n, (s, r) in out.items()]


def fields_list(schema, node, disc):
    return [(n, (s, r)) for n, s, r in fields(schema, node, disc)]


# ---- table cells

def cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def plain(value):
    if isinstance(value, float) and value.is_integer() and abs(value) < 1e15:
        return int(value)
    return [plain(v) for v in value] if isinstance(value, list) else value


def code(value):
    return "`" + json.dumps(plain(value), separators=(", ", ": ")) + "`"


def num(v):
    return ("%.10g" % v).replace("e+", "e") if isinstance(v, float) else str(v)


def number_range(n):
    lo = ("> " + num(n["exclusiveMinimum"])) if "exclusiveMinimum" in n else (
        (">= " + num(n["minimum"])) if "minimum" in n else None)
    hi = ("< " + num(n["exclusiveMaximum"])) if "exclusiveMaximum" in n else (
        ("<= " + num(n["maximum"])) if "maximum" in n else None)
    if "minimum" in n and "maximum" in n:
        return f"{num(n['minimum'])} to {num(n['maximum'])}"
    return ", ".join(x for x in (lo, hi) if x)


def type_text(schema, sub):
    name = ref_name(sub)
    if name in NAMED_TYPES:
        return NAMED_TYPES[name]
    n = resolve(schema, sub)
    if "const" in n:
        return "integer" if isinstance(n["const"], int) else "string"
    if "enum" in n:
        return "string"
    if "anyOf" in n:
        return "string"
    if "oneOf" in n and "type" not in n:
        return " or ".join(dict.fromkeys(b.get("type", "value") for b in n["oneOf"]))
    t = n.get("type")
    if t == "array":
        items = n.get("items", {})
        item = ref_name(items)
        count = n.get("minItems") if n.get("minItems") == n.get("maxItems") else None
        if item == "object":
            return "array of objects"
        if item == "light":
            return "array of lights"
        if item in ("track", "key"):
            return f"array of {item}s"
        if item == "color":
            return "array of colours"
        if item == "frame" and count == 2:
            return "[first, last]"
        inner = resolve(schema, items).get("type", "value")
        if count == 3 and inner == "number":
            return "[x, y, z]"
        if count == 2 and inner == "integer":
            return "[x, y]"
        return f"array of {inner}s"
    return t or "value"


def range_text(schema, sub):
    name = ref_name(sub)
    n = resolve(schema, sub)
    if name == "length":
        return "> 0; world, relative, pixels or hit ([lengths](#lengths))"
    if name == "frame_length":
        return "> 0; world or relative ([lengths](#lengths))"
    if name == "ease":
        return "[an ease](#interpolations-and-eases)"
    if name == "interp":
        return ", ".join(f"`{v}`" for v in n["enum"]) + " ([interpolations](#interpolations-and-eases))"
    if name == "value":
        return "the animated value's shape"
    if "const" in n:
        return code(n["const"])
    if "enum" in n:
        return ", ".join(f"`{v}`" for v in n["enum"])
    if "anyOf" in n:  # an object's type: its own names and the fractal types
        names = []
        for b in n["anyOf"]:
            names += resolve(schema, b).get("enum", [])
        return ", ".join(f"`{v}`" for v in names)
    arrays = [b for b in n.get("oneOf", []) if b.get("type") == "array" and "enum" in b.get("items", {})]
    if arrays:  # output.passes: names, or name -> storage
        storages = [b["additionalProperties"]["enum"] for b in n["oneOf"] if "additionalProperties" in b]
        presets = [v for b in n["oneOf"] if b.get("type") == "string" for v in b.get("enum", [])]
        return (("presets " + ", ".join(f"`{v}`" for v in presets) + "; " if presets else "") +
                "names " + ", ".join(f"`{v}`" for v in arrays[0]["items"]["enum"]) + "; storage " +
                ", ".join(f"`{v}`" for v in (storages[0] if storages else [])))
    parts = []
    if n.get("type") in ("number", "integer"):
        parts.append(number_range(n))
    if n.get("type") == "string" and "pattern" in n:
        parts.append("1 to 100 characters: letters, digits, `.`, `_`, `-`; not starting with `.`"
                     if "{0,99}" in n["pattern"] else f"pattern `{n['pattern']}`")
    if n.get("type") == "array":
        items = resolve(schema, n.get("items", {}))
        r = number_range(items) if items.get("type") in ("number", "integer") else ""
        if ref_name(n.get("items", {})) == "frame":
            r = "0 to 9999999"
        if r:
            parts.append("each " + r)
        lo, hi = n.get("minItems"), n.get("maxItems")
        if lo is not None and lo == hi:
            pass
        elif lo and hi:
            parts.append(f"{lo} to {hi} entries")
        elif lo:
            parts.append(f"at least {lo}")
        elif hi:
            parts.append(f"at most {hi}")
    if n.get("type") == "boolean":
        parts.append("`true`, `false`")
    return "; ".join(p for p in parts if p)


def default_text(sub, required):
    if "default" in sub:
        return code(sub["default"])
    if "x-default" in sub:
        return sub["x-default"]
    if isinstance(required, list):
        return "required: one of " + ", ".join(f"`{v}`" for v in required)
    return "required" if required else "—"


def sentence(text):
    text = (text or "").strip()
    if not text:
        return ""
    text = text[0].upper() + text[1:]
    return text if text.endswith(".") else text + "."


def row(paths, typ, rng, default, unit, meaning):
    return "| " + " | ".join(cell(x) for x in (", ".join(f"`{p}`" for p in paths), typ, rng or "—", default,
                                                unit or "—", meaning)) + " |"


HEADER = ["| path | type | range | default | unit | meaning |", "|---|---|---|---|---|---|"]


def table(schema, prefix, items):
    lines = list(HEADER)
    for name, sub, req in items:
        lines.append(row([f"{prefix}/{name}"], type_text(schema, sub), range_text(schema, sub),
                         default_text(sub, req), sub.get("x-unit"), sentence(sub.get("description"))))
    return lines


# ---- the document

def generate(schema, formulas, order):
    defs = schema["$defs"]
    fractal = defs["fractal"]["allOf"]
    common = fractal[0]["properties"]
    if set(common) != {k for k in FRACTAL_COMMON if "." not in k}:
        raise Fail("the schema's common fractal fields are " + ", ".join(sorted(common)) + " but FRACTAL_COMMON "
                   "in scripts/gen-scene-reference.py describes " +
                   ", ".join(sorted(k for k in FRACTAL_COMMON if "." not in k)))
    by_type = {}
    hybrid = None
    for part in fractal[1:]:
        values = if_values(schema, part["if"])["type"]
        if "hybrid" in values:
            hybrid = part["then"]
            continue
        for v in values:
            by_type[v] = part["then"].get("properties", {})
    for name in order:
        schema_params = list(by_type.get(name, {}))
        registry_params = [p["name"] for p in formulas[name]["parameters"]]
        if schema_params != registry_params:
            raise Fail(f"formula {name}: the schema has parameters {schema_params}, `formulas --json` "
                       f"{registry_params}: run scripts/update-schema.py")
    slot = hybrid["properties"]["sequence"]["items"]
    if set(slot["properties"]) | set(hybrid["properties"]) != {"formula", "iterations", "start", "stop",
                                                               "sequence", "repeat_from"}:
        raise Fail("the schema's hybrid fields are not the ones HYBRID in scripts/gen-scene-reference.py describes")

    L = []
    add = L.append

    def section(heading, intro, prefix, items):
        # A heading, a sentence or none, then the fields' table: the shape of most of the reference.
        add(heading)
        add("")
        if intro:
            add(intro)
            add("")
        L.extend(table(schema, prefix, items))
        add("")
    add("# Scene reference")
    add("")
    add("Every field of a scene or timeline file: its JSON path, type, range, default, unit and meaning.")
    add("")
    add("Generated by `scripts/gen-scene-reference.py` from `timelines/schema/timeline.schema.json` and "
        "`bulbfarm formulas --json`; do not edit it by hand (the test `test_scene_reference` fails when it is "
        "not what the script writes). How the pieces fit together, with examples: [scenes.md](scenes.md).")
    add("")
    add("In paths, `N` and `K` stand for array indices. A field left out takes its default; \"required\" "
        "fields have none. Colours are scene-linear Rec.709 `[r, g, b]`, each >= 0. A bad value is refused "
        "by `bulbfarm check` with file:line:column, the field's path and a did-you-mean.")
    add("")
    sections = [("Top level", "top-level"), ("output", "output"), ("camera", "camera"), ("Objects", "objects"),
                ("Lights", "lights"), ("background and fog", "background-and-fog"), ("render", "render"),
                ("Lengths", "lengths"), ("Animation", "animation"),
                ("Interpolations and eases", "interpolations-and-eases")]
    add("Contents: " + ", ".join(f"[{t}](#{a})" for t, a in sections) + ".")
    add("")

    section("## Top level", sentence(schema["description"].split(". ")[0]) + " Only `objects` is required.", "",
            fields(schema, schema))
    section("## output", "Image size, samples, frames and files.", "/output", fields(schema, defs["output"]))
    section("### output.exr", "How each frame's EXR is written; R, G, B, A are always written, as half.",
            "/output/exr", fields(schema, defs["output"]["properties"]["exr"]))
    section("## camera", "A pinhole camera.", "/camera", fields(schema, defs["camera"]))

    add("## Objects")
    add("")
    add("`objects` is an array; each entry has a `type` and the fields of that type. CSG nodes hold child "
        "objects in their own `objects`, which take the same fields (paths `/objects/N/objects/K/...`), "
        "nested at most 16 levels deep.")
    add("")
    base = fields(schema, defs["object"])
    section("### Every object", None, "/objects/N", base)
    section("### transform", None, "/objects/N/transform", fields(schema, defs["transform"]))
    section("### material", "Leaves use it; a CSG node's material is the default of its children's, field by field.",
            "/objects/N/material", fields(schema, defs["material"]))
    base_names = {n for n, _, _ in base}

    def own(type_value):
        return [(n, s, r) for n, s, r in fields(schema, defs["object"], ("type", type_value))
                if n not in base_names and n not in common and n not in by_type.get(type_value, {})]

    for shape in ("sphere", "box"):
        section(f"### `{shape}`", f"An exact {shape} about the object's origin.", "/objects/N", own(shape))
    csg_types = ["union", "intersection", "difference", "smooth_union"]
    seen, items = set(), []
    for t in csg_types:
        for n, s, r in own(t):
            key = (n, json.dumps(s, sort_keys=True))
            if key not in seen:
                seen.add(key)
                items.append((n, s, r))
    section("### CSG: " + ", ".join(f"`{t}`" for t in csg_types),
            "union is the minimum of the children's distances, intersection the maximum, difference max(a, -b), "
            "smooth_union a union whose seams are blended over `smoothness`.", "/objects/N", items)

    add("### Every fractal")
    add("")
    add("A fractal object is `{\"type\": FORMULA, ...}` with the formula's parameters (below) and these "
        "fields. `bulbfarm formulas` lists the same library.")
    add("")
    lines = list(HEADER)
    for name, sub in common.items():
        d = FRACTAL_COMMON[name]
        lines.append(row([f"/objects/N/{name}"], type_text(schema, sub), range_text(schema, sub),
                         default_text(d, False), d.get("x-unit"), d["description"]))
        for part, part_sub in sub.get("properties", {}).items():  # an object's fields (clip's)
            p = FRACTAL_COMMON[f"{name}.{part}"]
            lines.append(row([f"/objects/N/{name}/{part}"], type_text(schema, part_sub), range_text(schema, part_sub),
                             default_text(p, False), p.get("x-unit"), p["description"]))
    L += lines
    add("")
    add("### `hybrid`")
    add("")
    add("A hybrid runs formulas in turn as Mandelbulber2's slots do: a slot runs `iterations` times in a row, "
        "only between its `start` and `stop` iteration, and after the last slot the order goes on from "
        "`repeat_from`. A slot takes its formula's parameters (listed with each formula, path "
        "`/objects/N/sequence/K/PARAMETER`), and every one of them can be keyed. A hybrid also takes the fields "
        "of every fractal.")
    add("")
    lines = list(HEADER)
    for name, sub in hybrid["properties"].items():
        d = HYBRID[name]
        lines.append(row([f"/objects/N/{name}"], type_text(schema, sub), range_text(schema, sub),
                         default_text(d, name in hybrid.get("required", [])), None, d["description"]))
    for name, sub in slot["properties"].items():
        d = HYBRID["slot." + name if name == "iterations" else name]
        lines.append(row([f"/objects/N/sequence/K/{name}"], type_text(schema, sub), range_text(schema, sub),
                         default_text(d, name in slot.get("required", [])), None, d["description"]))
    L += lines
    add("")

    add("### The formulas")
    add("")
    add("Each formula below is a `type` of its own and a `formula` of a hybrid slot. \"DE\" is the distance "
        "estimate the formula carries; a hybrid uses the log or linear estimate that most of its iterations "
        "carry (ties: linear). The defaults of the Mandelbulber2 formulas are Mandelbulber2's.")
    add("")
    for name in order:
        f = formulas[name]
        title = f"`{name}`" + (" and `julia`" if name == "mandelbulb" else "")
        add(f"#### {title}")
        add("")
        facts = [f"DE: {DERIVATIVES.get(f['derivative'], f['derivative'])}",
                 "Julia mode: " + ("yes" if f["julia"] else "no"),
                 "interior: " + ("yes" if f["interior"] else "no"),
                 f"iterations {f['iterations']}, bailout {num(f['bailout'])}, "
                 f"bound radius {f['bound_radius']:.6g} by default"]
        if f.get("mandelbulber2"):
            facts.append(f"Mandelbulber2: {f['mandelbulber2']}")
        text = f"{f['title']}. {sentence(f['doc'])} " + "; ".join(facts) + "."
        if name == "mandelbulb":
            text += (" `\"type\": \"julia\"` is this formula in Julia mode (`\"julia\": true`), with the same "
                     "parameters.")
        add(text)
        add("")
        if not f["parameters"]:
            add("No parameters of its own.")
            add("")
            continue
        lines = list(HEADER)
        for p in f["parameters"]:
            sub = by_type[name][p["name"]]
            lines.append(row([f"/objects/N/{p['name']}", f"/objects/N/sequence/K/{p['name']}"],
                             {"choice": "string", "vec3": "[x, y, z]"}.get(p["type"], p["type"]),
                             range_text(schema, sub), code(p["default"]), p.get("unit"), sentence(p["doc"])))
        L += lines
        add("")

    add("## Lights")
    add("")
    add("`lights` is an array of at most 8; without `lights` a scene gets the default lights below (top "
        "level), and `\"lights\": []` means ambient light only.")
    add("")
    light_base = fields(schema, defs["light"])
    section("### Every light", None, "/lights/N", light_base)
    lb = {n for n, _, _ in light_base}
    for t, text in (("directional", "Parallel rays from one direction."),
                    ("point", "Light from a point; its intensity falls off with the square of the distance."),
                    ("sky", "The background gradient seen in the direction of the normal, scaled by ambient "
                            "occlusion; it keeps the form of shadowed regions readable. It casts no shadows.")):
        add(f"### `{t}`")
        add("")
        add(text)
        add("")
        items = [(n, s, r) for n, s, r in fields(schema, defs["light"], ("type", t)) if n not in lb]
        if items:
            L += table(schema, "/lights/N", items)
        else:
            add("No fields besides `type`, `color` and `intensity`.")
        add("")

    section("## background and fog", sentence(schema["properties"]["background"]["description"]),
            "/background", fields(schema, schema["properties"]["background"]))
    add(sentence(schema["properties"]["fog"]["description"]) + " Give `density` or `distance`, not both.")
    add("")
    L += table(schema, "/fog", fields(schema, schema["properties"]["fog"]))
    add("")

    section("## render", "How rays are marched and shaded.", "/render", fields(schema, defs["render"]))

    add("## Lengths")
    add("")
    add(defs["length"]["description"])
    add("Fields marked \"world or relative\" need one value for the whole frame and take only those two.")
    add("")
    add("| form | unit | meaning |")
    add("|---|---|---|")
    add("| `0.5` | world units (`ao_radius`: x hit distance) | A bare positive number. |")
    for branch in defs["length"]["oneOf"][1:]:
        (unit, sub), = branch["properties"].items()
        add(f"| `{{\"{unit}\": 0.5}}` | {unit} | {cell(sentence(sub.get('description')))} |")
    add("")

    add("## Animation")
    add("")
    add("A timeline is a scene plus `\"version\": 1` and any of `tracks`, `zoom` and `orbit`. Per frame the "
        "tracks are applied first, then the zoom, then the orbit.")
    add("")
    section("### tracks", "Any number, vector or colour of the scene can be keyed; other values (strings, booleans) "
            "step.", "/tracks/N", fields(schema, defs["track"]))
    section("### keys", None, "/tracks/N/keys/K", fields(schema, defs["key"]))
    for helper in ("zoom", "orbit"):
        section(f"### {helper}", sentence(defs[helper]["description"]), f"/{helper}", fields(schema, defs[helper]))

    add("## Interpolations and eases")
    add("")
    add("Interpolations (`interp`): " + defs["interp"]["description"])
    add("")
    add("Eases (`ease`): " + defs["ease"]["description"] + " Named: " +
        ", ".join(f"`{v}`" for v in defs["ease"]["oneOf"][0]["enum"]) + "; control points: x1 and x2 in "
        "[0, 1], y1 and y2 in [-10, 10].")
    return "\n".join(L).rstrip("\n") + "\n"


# ---- --check: every field of the schema is in the reference (a walk of its own)

LENGTH_DEFS = ("length", "frame_length")


def walk(schema, node, path, ctx, stack, out, lengths):
    """Records (path, innermost discriminator values or None) for every property of the schema."""
    if not isinstance(node, dict):
        return
    name = ref_name(node)
    if name:
        if name in LENGTH_DEFS:
            for branch in schema["$defs"][name]["oneOf"]:
                lengths.update(branch.get("properties", {}))
            return
        if name in stack:
            return
        walk(schema, schema["$defs"][name], path, ctx, stack + (name,), out, lengths)
    for key, sub in node.get("properties", {}).items():
        out.append((path + "/" + key, ctx))
        walk(schema, sub, path + "/" + key, ctx, stack, out, lengths)
    if isinstance(node.get("items"), dict):
        walk(schema, node["items"], path + "/*", ctx, stack, out, lengths)
    for key in ("allOf", "anyOf", "oneOf"):
        for sub in node.get(key, []):
            walk(schema, sub, path, ctx, stack, out, lengths)
    if "if" in node:
        cond = node["if"].get("properties", {})
        values = None
        for sub in cond.values():
            if "const" in sub:
                values = {sub["const"]}
            elif "enum" in sub:
                values = set(sub["enum"])
        walk(schema, node.get("then", {}), path, values or ctx, stack, out, lengths)
        walk(schema, node.get("else", {}), path, None, stack, out, lengths)


def read_reference(text):
    rows, heading = [], ""
    for line in text.splitlines():
        if line.startswith("#"):
            heading = line
        elif line.startswith("| `"):
            first = line.split(" | ")[0]
            paths = [re.sub(r"/[A-Z](?=/|$)", "/*", p) for p in re.findall(r"`([^`]*)`", first)]
            rows.append((heading, paths, first))
    return rows


def check_complete(schema, text):
    records, lengths = [], set()
    walk(schema, schema, "", None, (), records, lengths)
    rows = read_reference(text)
    problems = []
    for path, ctx in records:
        shown = path.replace("*", "N", 1).replace("*", "K", 1).replace("*", "M")
        hits = [h for h, paths, _ in rows if path in paths]
        if not hits:
            problems.append(f"{shown} is in the schema but not in docs/scene-reference.md")
            continue
        for v in sorted(ctx or []):
            if not any(f"`{v}`" in h for h in hits):
                problems.append(f"{shown} (for `{v}`) is in the schema but not in a section of "
                                f"docs/scene-reference.md that names `{v}`")
    length_rows = " ".join(first for h, _, first in rows if "Lengths" in h)
    for unit in sorted(lengths):
        if f'"{unit}"' not in length_rows:
            problems.append(f"the length unit '{unit}' is in the schema but not in the Lengths of "
                            "docs/scene-reference.md")
    return problems, len(records)


def check_documented(schema):
    """Every hand-written field has a sentence and a default (value or phrase) or is required."""
    problems = []

    def visit(node, where):
        if isinstance(node, dict):
            props = node.get("properties")
            if isinstance(props, dict):
                required = set(node.get("required", []))
                for b in node.get("oneOf", []) + node.get("anyOf", []):
                    required |= set(b.get("required", []))
                for key, sub in props.items():
                    ptr = f"{where}/properties/{key}"
                    if not sub.get("description"):
                        problems.append(f"{ptr} has no description")
                    in_length = any(f"/$defs/{d}/" in ptr for d in LENGTH_DEFS)
                    if not in_length and key not in required and "default" not in sub and "x-default" not in sub:
                        problems.append(f"{ptr} has neither a default nor an x-default and is not required")
            for key, sub in node.items():
                if where == "/$defs" and key in ("fractal", "fractal_types"):
                    continue  # generated: described by the registry
                if key != "if":
                    visit(sub, f"{where}/{key}")
        elif isinstance(node, list):
            for i, sub in enumerate(node):
                visit(sub, f"{where}/{i}")

    visit(schema, "")
    return problems


# ---- --check: the schema's defaults are the parser's

def fill(schema, formulas, obj, node, disc_key=None, log=None, where=""):
    """Writes every field's default into obj (a probe document's object) where it is left out; appends
    (JSON pointer, value) of each default written to log."""
    log = [] if log is None else log
    disc = None
    if disc_key:
        for name, sub, _ in fields(schema, node):
            if name == disc_key and disc_key not in obj and "default" in sub:
                obj[disc_key] = sub["default"]
                log.append((f"{where}/{disc_key}", sub["default"]))
        disc = (disc_key, obj.get(disc_key))
    fractal_type = disc is not None and (disc[1] in formulas or disc[1] in ("julia", "hybrid"))
    for name, sub, _ in fields(schema, node, disc):
        r = resolve(schema, sub)
        if name not in obj:
            if "default" in sub:
                obj[name] = copy.deepcopy(sub["default"])
                log.append((f"{where}/{name}", sub["default"]))
            elif r.get("type") == "object" and "properties" in r and name not in ("zoom", "orbit", "clip"):
                obj[name] = {}
        if name in obj and isinstance(obj[name], dict) and r.get("type") == "object" and "properties" in r:
            fill(schema, formulas, obj[name], sub, None, log, f"{where}/{name}")
        item = ref_name(r.get("items", {}))
        if name in obj and isinstance(obj[name], list) and item in ("object", "light", "track", "key"):
            for i, entry in enumerate(obj[name]):
                fill(schema, formulas, entry, schema["$defs"][item], "type" if item in ("object", "light") else None,
                     log, f"{where}/{name}/{i}")
    if fractal_type:
        fill_fractal(formulas, obj, log, where)
    return log


def fill_fractal(formulas, obj, log, where):
    before = copy.deepcopy(obj)
    t = obj["type"]
    if t == "hybrid":
        infos = []
        for s in obj["sequence"]:
            info = formulas[s["formula"]]
            infos.append(info)
            for p in info["parameters"]:
                s.setdefault(p["name"], copy.deepcopy(p["default"]))
            s.setdefault("iterations", HYBRID["slot.iterations"]["default"])
            s.setdefault("start", HYBRID["start"]["default"])
            s.setdefault("stop", HYBRID["stop"]["default"])
        obj.setdefault("repeat_from", HYBRID["repeat_from"]["default"])
        obj.setdefault("iterations", max(i["iterations"] for i in infos))
        obj.setdefault("bailout", max(i["bailout"] for i in infos))
    else:
        info = formulas["mandelbulb" if t == "julia" else t]
        for p in info["parameters"]:
            obj.setdefault(p["name"], copy.deepcopy(p["default"]))
        obj.setdefault("iterations", info["iterations"])
        obj.setdefault("bailout", info["bailout"])
    julia = FRACTAL_COMMON["julia"]
    obj.setdefault("julia", julia["x-default-julia"] if t == "julia" else julia["default"])
    obj.setdefault("c", copy.deepcopy(FRACTAL_COMMON["c"]["default"]))
    for key, value in obj.items():
        if key not in before:
            log.append((f"{where}/{key}", value))
        elif key == "sequence":
            for i, (old, new) in enumerate(zip(before[key], value)):
                log += [(f"{where}/sequence/{i}/{k}", v) for k, v in new.items() if k not in old]


def set_pointer(doc, pointer, value):
    """doc with value at pointer, the objects on the way created."""
    doc = copy.deepcopy(doc)
    node = doc
    parts = pointer.strip("/").split("/")
    for part in parts[:-1]:
        node = node[int(part)] if isinstance(node, list) else node.setdefault(part, {})
    node[parts[-1]] = copy.deepcopy(value)
    return doc


def probes(order, formulas):
    """(name, document, frame): scenes with fields left out; --check writes their defaults out."""
    sphere = {"type": "sphere"}
    shapes = [{"type": "sphere"}, {"type": "box", "transform": {"position": [1.2, 0, 0]}},
              {"type": "smooth_union", "objects": [{"type": "sphere", "transform": {"position": [-1.2, 0, 0]}},
                                                   {"type": "box"}]},
              {"type": "difference", "objects": [{"type": "box"}, {"type": "sphere"}]},
              {"type": "intersection", "objects": [{"type": "box"}, {"type": "sphere"}]},
              {"type": "union", "objects": [{"type": "sphere", "transform": {"position": [0, 1.2, 0]}}]}]
    out = [
        ("scene", {"objects": [sphere]}, None),
        ("shapes", {"objects": shapes}, None),
        ("lights", {"objects": [sphere], "lights": [{"type": "directional"}, {"type": "point"},
                                                     {"type": "sky"}, {}]}, None),
        ("fog", {"objects": [sphere], "fog": {"density": 0.2}}, None),
        ("timeline", {"version": 1, "output": {"frames": [0, 9]}, "camera": {"position": [0, 0.4, -3.2]},
                      "objects": [{"type": "mandelbulb", "power": 8}],
                      "tracks": [{"path": "/objects/0/power",
                                  "keys": [{"frame": 0, "value": 8}, {"frame": 9, "value": 7}]}],
                      "zoom": {"target": [0, 0, 0], "end_distance": 2}, "orbit": {}}, 5),
    ]
    # One fractal per scene, framed by its bound, so that each one's defaults show in the pixels.
    fractals = [{"type": name} for name in order] + [
        {"type": "julia"}, {"type": "mandelbulb", "material": {"palette": [[1, 0.2, 0.1], [0.1, 0.2, 1]]}},
        # start and stop given on one slot each, so that the other slot's defaults decide the order
        {"type": "hybrid", "sequence": [{"formula": "mandelbox", "iterations": 2, "stop": 3},
                                        {"formula": "mandelbulb_latitude", "start": 0}]},
        {"type": "hybrid", "sequence": [{"formula": "mandelbox", "stop": 3},  # long orbits: stop shows
                                        {"formula": "mandelbox", "scale": -1.5, "start": 0}]}]
    for i, f in enumerate(fractals):
        bound = formulas[f["sequence"][0]["formula"] if f["type"] == "hybrid" else
                         "mandelbulb" if f["type"] == "julia" else f["type"]]["bound_radius"]
        out.append((f"fractal-{i}-{f['type']}", {"objects": [f], "camera": {"position": [0.4, 0.6, -2.5 * bound]}},
                    None))
    return out


def run_probe(bulbfarm, doc, frame, directory):
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, "probe.json"), "w") as f:
        json.dump(doc, f, indent=1)
    check = subprocess.run([bulbfarm, "check", "probe.json"], cwd=directory, capture_output=True, text=True)
    if check.returncode != 0:
        return None, None, check.stderr.strip()
    command = [bulbfarm, "render", "probe.json", "--width", "32", "--height", "18", "--threads", "1",
               "--out", "probe.exr"] + (["--frame", str(frame)] if frame is not None else [])
    render = subprocess.run(command, cwd=directory, capture_output=True, text=True)
    if render.returncode != 0:
        return None, None, render.stderr.strip()
    pixels = re.search(r"pixel sha1 ([0-9A-Fa-f]{40})", render.stdout)
    return check.stdout, pixels.group(1) if pixels else render.stdout, None


def check_defaults(schema, formulas, order, bulbfarm):
    problems, culprits = [], {}  # culprits: the field's path, indices as N and K -> the default written
    with tempfile.TemporaryDirectory(prefix="scene-reference-") as tmp:
        for name, doc, frame in probes(order, formulas):
            explicit = copy.deepcopy(doc)
            written = fill(schema, formulas, explicit, schema)
            a_check, a_pixels, a_err = run_probe(bulbfarm, doc, frame, os.path.join(tmp, name, "left-out"))
            b_check, b_pixels, b_err = run_probe(bulbfarm, explicit, frame, os.path.join(tmp, name, "written-out"))
            if a_err:
                problems.append(f"probe '{name}' (defaults left out) is refused: {a_err}")
                continue
            if (b_check, b_pixels) == (a_check, a_pixels):
                continue
            # Name the fields: write out one default at a time (each field's path once per probe).
            tried, found = set(), False
            for i, (pointer, value) in enumerate(written):
                path = re.sub(r"/\d+(?=/)", "/N", pointer, count=1)
                path = re.sub(r"/\d+(?=/)", "/K", path)
                parent = explicit
                for part in pointer.strip("/").split("/")[:-1]:
                    parent = parent[int(part)] if isinstance(parent, list) else parent[part]
                kind = (path, parent.get("type", parent.get("formula")))  # c matters to a julia, not a box
                if kind in tried or path in culprits:
                    found = found or path in culprits
                    continue
                tried.add(kind)
                c_check, c_pixels, c_err = run_probe(bulbfarm, set_pointer(doc, pointer, value), frame,
                                                     os.path.join(tmp, name, f"one-{i}"))
                if c_err or (c_check, c_pixels) != (a_check, a_pixels):
                    culprits[path] = (value, c_err)
                    found = True
            if found:
                continue
            if b_err:
                problems.append(f"probe '{name}' with the schema's defaults written out is refused by bulbfarm: "
                                f"{b_err}")
            elif a_check != b_check:
                diff = "\n".join(difflib.unified_diff(a_check.splitlines(), b_check.splitlines(), "left out",
                                                      "written out", lineterm="", n=0))
                problems.append(f"probe '{name}': the defaults written out together change `bulbfarm check`'s "
                                f"summary:\n{diff}")
            else:
                problems.append(f"probe '{name}': the defaults written out together change the rendered pixels "
                                f"({a_pixels} left out, {b_pixels} written out)")
    for path, (value, err) in culprits.items():
        problems.append(f"the default of {path} is {json.dumps(value)} in the schema (or the formula library), "
                        "but the parser's is another: written out, it changes what bulbfarm renders" +
                        (f" (refused: {err})" if err else ""))
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--bulbfarm", default=os.path.join(REPO, "build", "app", "bulbfarm"))
    parser.add_argument("--check", action="store_true", help="exit 1 if the reference is stale or incomplete, "
                        "or the schema's defaults are not the parser's")
    parser.add_argument("--out", default=OUT,
                        help="the reference to write or check (default: docs/scene-reference.md)")
    args = parser.parse_args()
    args.bulbfarm = os.path.abspath(args.bulbfarm)  # the probes run in a temporary directory
    try:
        schema, formulas, order = load(args.bulbfarm)
        text = generate(schema, formulas, order)
    except Fail as e:
        print(f"gen-scene-reference.py: error: {e}", file=sys.stderr)
        return 1
    rel = os.path.relpath(args.out, REPO)
    if not args.check:
        tmp = args.out + ".tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, args.out)
        print(f"gen-scene-reference.py: wrote {rel} ({text.count(chr(10))} lines)")
        return 0

    problems = []
    try:
        with open(args.out, encoding="utf-8") as f:
            current = f.read()
    except OSError as e:
        current = ""
        problems.append(f"cannot read {rel}: {e}")
    if current and current != text:
        diff = list(difflib.unified_diff(current.splitlines(), text.splitlines(), f"{rel} (on disk)",
                                         f"{rel} (as generated)", lineterm="", n=1))
        shown = "\n".join(diff[:40]) + ("\n  ..." if len(diff) > 40 else "")
        problems.append(f"{rel} is not what the generator writes (edited by hand, or the schema or the formula "
                        f"library changed): run scripts/gen-scene-reference.py\n{shown}")
    missing, fields_checked = check_complete(schema, current) if current else ([], 0)
    problems += missing
    problems += check_documented(schema)
    problems += check_defaults(schema, formulas, order, args.bulbfarm)
    if problems:
        for p in problems:
            print(f"gen-scene-reference.py: FAIL: {p}", file=sys.stderr)
        return 1
    print(f"gen-scene-reference.py: {rel} is current; all {fields_checked} fields of the schema are in it; "
          f"the schema's defaults match the parser on {len(probes(order, formulas))} probe scenes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
