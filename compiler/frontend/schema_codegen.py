"""Generate ``compiler/frontend/_mission_schema.py``: the mission schema as Python code.

    python -m compiler.frontend.schema_codegen            # exit 1 if the schema changed since
    python -m compiler.frontend.schema_codegen --update   # regenerate after a schema edit

``grammars/auvgeojson.schema.json`` stays the definition and ``jsonschema_rs`` its judge.
The generated module is a second reader of the same schema for one question only, "is this
small document valid?", answered without importing ``jsonschema_rs`` (whose compiled module
loads email.utils, socket, decimal, datetime and ipaddress: 17 ms of every ``auvc lint``).
fastjsonschema writes it (draft-07; a developer dependency, in the ``test`` extra); the one
line it adds that imports fastjsonschema at run time is replaced by the two exception
classes the code raises, so the module needs nothing but the standard library.

The code is draft-07 and the schema 2020-12, so the schema may use only keywords that mean
the same in both (``SAME_IN_DRAFT7``): no ``prefixItems``, ``pattern`` (Python's ``$`` also
matches before a final newline), ``format`` or ``$ref`` beside other keywords, and
``const`` / ``enum`` values that are strings, or booleans under ``"type": "boolean"``
(Python's ``True == 1``). Generation refuses any other.
``tests/test_mission_schema_fast.py`` checks that the module was generated from the current
schema and that its verdict is ``jsonschema_rs``'s on every example, fixture, conformance
file and thousands of mutants.

This is a developer tool: nothing in the compiler imports it.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path
from typing import Any

from compiler.resources import grammar_file

SCHEMA_FILE = "auvgeojson.schema.json"
TARGET = Path(__file__).with_name("_mission_schema.py")
COMMAND = "python -m compiler.frontend.schema_codegen --update"

# Keywords whose draft-07 meaning (fastjsonschema's) is their 2020-12 meaning here.
SAME_IN_DRAFT7 = frozenset(
    {
        "$schema",
        "$id",
        "$ref",
        "$defs",
        "title",
        "description",
        "type",
        "properties",
        "required",
        "additionalProperties",
        "items",
        "enum",
        "const",
        "allOf",
        "anyOf",
        "not",
        "if",
        "then",
        "else",
        "minItems",
        "maxItems",
        "minLength",
        "maxLength",
        "minimum",
        "maximum",
        "exclusiveMinimum",
        "exclusiveMaximum",
    }
)
_SCHEMA_MAPS = ("properties", "$defs")  # their keys are names, not keywords
_SCHEMA_LISTS = ("allOf", "anyOf")
_SCHEMA_VALUES = ("items", "additionalProperties", "not", "if", "then", "else")
_RUNTIME_IMPORT = "from fastjsonschema import JsonSchemaValueException, JsonSchemaValuesException"
_EXCEPTIONS = '''class JsonSchemaValueException(ValueError):
    """A value the schema rejects (fastjsonschema's class, without its details)."""

    def __init__(self, message, value=None, name=None, definition=None, rule=None):
        super().__init__(message)


class JsonSchemaValuesException(JsonSchemaValueException):
    """Several rejections at once (raised only when fast_fail is off)."""

    def __init__(self, errors):
        super().__init__("; ".join(str(e) for e in errors))'''


def unsupported(schema: Any, where: str = "#") -> list[str]:
    """Where the schema uses what the draft-07 code would read differently."""
    problems: list[str] = []
    if isinstance(schema, bool):
        return problems
    if not isinstance(schema, dict):
        return [f"{where}: a schema must be an object or a boolean"]
    for key, value in schema.items():
        here = f"{where}/{key}"
        if key not in SAME_IN_DRAFT7:
            problems.append(f"{here}: keyword {key!r} is not read the same by draft-07 code")
        elif key in _SCHEMA_MAPS:
            for name, sub in value.items():
                problems += unsupported(sub, f"{here}/{name}")
        elif key in _SCHEMA_LISTS:
            for i, sub in enumerate(value):
                problems += unsupported(sub, f"{here}/{i}")
        elif key in _SCHEMA_VALUES:
            problems += unsupported(value, here)
        elif key in ("const", "enum"):
            values = [value] if key == "const" else value
            if not all(_compares_the_same(v, schema.get("type")) for v in values):
                problems.append(
                    f"{here}: Python compares only strings, and booleans under "
                    '"type": "boolean", the way JSON Schema does'
                )
    if "$ref" in schema and set(schema) - {"$ref", "description", "title"}:
        problems.append(f"{where}: $ref beside other keywords (draft-07 ignores them)")
    return problems


def _compares_the_same(value: Any, declared: Any) -> bool:
    # True == 1 == 1.0 in Python; in JSON Schema true is not 1. A declared boolean type
    # turns numbers away before const or enum is looked at.
    return isinstance(value, str) or (isinstance(value, bool) and declared == "boolean")


def schema_digest(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def generate() -> str:
    """The module's text for the current schema; ``ValueError`` naming what is unsupported."""
    import fastjsonschema

    text = grammar_file(SCHEMA_FILE).read_text(encoding="utf-8")
    schema = json.loads(text)
    problems = unsupported(schema)
    if problems:
        raise ValueError("the schema cannot be generated as draft-07 code:\n" + "\n".join(problems))
    code = fastjsonschema.compile_to_code(schema)
    if code.count(_RUNTIME_IMPORT) != 1:
        raise ValueError(f"fastjsonschema's output no longer has the line {_RUNTIME_IMPORT!r}")
    function = next(
        (line.split("(")[0][4:] for line in code.splitlines() if line.startswith("def validate")),
        None,
    )
    if function is None:
        raise ValueError("fastjsonschema's output has no validation function")
    header = (
        f'"""Generated by ``{COMMAND}`` from grammars/{SCHEMA_FILE}:\n'
        f"do not edit. fastjsonschema {fastjsonschema.VERSION}; see schema_codegen.py.\n"
        '"""\n'
        "# fmt: off\n"
        "# ruff: noqa\n"
        f'SCHEMA_SHA256 = "{schema_digest(text)}"\n'
    )
    footer = (
        "\n\ndef is_valid(data):\n"
        '    """Whether the schema accepts ``data`` (a value as json.loads returns it)."""\n'
        "    try:\n"
        f"        {function}(data)\n"
        "    except JsonSchemaValueException:\n"
        "        return False\n"
        "    return True\n"
    )
    return header + code.replace(_RUNTIME_IMPORT, _EXCEPTIONS) + footer


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--update", action="store_true", help="write the module")
    args = parser.parse_args(argv)
    if args.update:
        try:
            text = generate()
        except ValueError as error:
            print(f"error: {error}", file=sys.stderr)
            return 1
        TARGET.write_text(text, encoding="utf-8")
        print(f"wrote {TARGET}")
        return 0
    # Current means generated from this schema; another fastjsonschema release may word
    # the same code differently, which the equivalence tests judge.
    if generated_from() != schema_digest(grammar_file(SCHEMA_FILE).read_text(encoding="utf-8")):
        print(f"{TARGET} is stale: run {COMMAND}", file=sys.stderr)
        return 1
    print(f"{TARGET} is current")
    return 0


def generated_from() -> str | None:
    """The schema digest the committed module records, read without importing it."""
    if not TARGET.is_file():
        return None
    for line in TARGET.read_text(encoding="utf-8").splitlines()[:8]:
        if line.startswith("SCHEMA_SHA256 = "):
            return line.split('"')[1]
    return None


if __name__ == "__main__":
    raise SystemExit(main())
