"""What the command line keeps between runs (compiler/runcache.py).

What must hold: a class built from the cache has the very methods Python would compile
(same code, same behaviour); a second run compiles, parses and validates nothing it did
before, so a clean small lint loads neither jsonschema_rs nor tomllib; a remembered TOML
table is a fresh copy; a rejection is never remembered; the cache is written only where
and when Python writes bytecode; a corrupt, foreign or unwritable cache costs time, never a
run; classes outside the package are left to Python; without ``install`` nothing changes.
"""

from __future__ import annotations

import dataclasses
import json
import marshal
import os
import subprocess
import sys
import types
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from compiler import runcache, toml_input
from compiler.profiles import load_profile

ROOT = Path(__file__).resolve().parents[1]
SMALL = ROOT / "examples" / "sidescan_lines.geojson"

# Imports auvc's data model under the cache and prints what the cache did, and every
# generated method's code, marshalled, so two runs can be compared byte for byte.
_PROBE = """
import dataclasses, json, marshal, sys
from compiler import runcache
runcache.install()
cache = runcache.method_exec()
import compiler.diagnostics, compiler.ir, compiler.profiles, compiler.pipeline
runcache.save()
methods = {}
for name in ("compiler.diagnostics", "compiler.ir", "compiler.profiles", "compiler.pipeline"):
    for attr, cls in vars(sys.modules[name]).items():
        if isinstance(cls, type) and dataclasses.is_dataclass(cls) and cls.__module__ == name:
            for method in ("__init__", "__repr__", "__eq__", "__hash__", "__setattr__"):
                function = cls.__dict__.get(method)
                if function is not None and hasattr(function, "__code__"):
                    methods[f"{name}.{attr}.{method}"] = marshal.dumps(function.__code__).hex()
print(json.dumps({"hits": cache.hits, "misses": cache.misses, "methods": methods,
                  "path": str(runcache.cache_path())}))
"""


def _environment(prefix: Path, *, write: bool = True) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["PYTHONPYCACHEPREFIX"] = str(prefix)
    env["PYTHONPATH"] = str(ROOT)
    if not write:
        env["PYTHONDONTWRITEBYTECODE"] = "1"
    return env


def _probe(env: dict[str, str], script: str = _PROBE) -> Any:
    """What ``script``, run in a fresh interpreter, prints as JSON."""
    done = subprocess.run(
        [sys.executable, "-c", script],
        env=env,
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    return json.loads(done.stdout)


def test_a_second_run_compiles_nothing_and_gets_the_same_methods(tmp_path: Path) -> None:
    env = _environment(tmp_path)
    first = _probe(env)
    # A few texts repeat within a run (two classes with the same fields and options).
    assert first["misses"] > 100 and first["hits"] < first["misses"]
    assert Path(str(first["path"])).is_file()
    second = _probe(env)
    assert second["misses"] == 0 and second["hits"] == first["hits"] + first["misses"]
    assert second["methods"] == first["methods"]  # the code Python compiles, byte for byte
    assert len(first["methods"]) > 50


def test_nothing_is_written_where_python_writes_no_bytecode(tmp_path: Path) -> None:
    result = _probe(_environment(tmp_path, write=False))
    assert result["misses"] > 100
    assert not list(tmp_path.rglob("auvc-runcache.*"))


def test_a_corrupt_cache_is_a_miss_and_is_rewritten(tmp_path: Path) -> None:
    env = _environment(tmp_path)
    path = Path(str(_probe(env)["path"]))
    good = _probe(env)["methods"]
    for garbage in (b"", b"\x00not marshal", marshal.dumps(("wrong magic", {})), b"\xe3" * 64):
        path.write_bytes(garbage)
        again = _probe(env)
        assert again["misses"] > 100
        assert again["methods"] == good
    assert _probe(env)["misses"] == 0  # the last run wrote a good cache back


def test_the_command_line_uses_the_cache_and_prints_the_same(tmp_path: Path) -> None:
    env = _environment(tmp_path)
    argv = [sys.executable, "-m", "compiler.cli.main", "lint", "--isolated", str(SMALL)]
    runs = [
        subprocess.run(argv, env=env, cwd=ROOT, capture_output=True, text=True, timeout=120)
        for _ in range(2)
    ]
    assert [r.returncode for r in runs] == [0, 0]
    assert runs[0].stdout == runs[1].stdout and "All checks passed" in runs[0].stdout
    assert len(list(tmp_path.rglob("auvc-runcache.*.marshal"))) == 1
    assert not list(tmp_path.rglob("*.tmp"))


_LEG = (
    "from dataclasses import dataclass, field\n"
    "@dataclass(frozen=True)\n"
    "class Leg:\n"
    "    '''A probe.'''\n"
    "    depth: float\n"
    "    speed: float = 1.5\n"
    "    names: tuple = field(default=())\n"
)


def _define(module_name: str, monkeypatch: pytest.MonkeyPatch) -> type:
    """``Leg`` defined in a module of that name (dataclasses looks the module up)."""
    module = types.ModuleType(module_name)
    monkeypatch.setitem(sys.modules, module_name, module)
    exec(compile(_LEG, f"<{module_name}>", "exec"), module.__dict__)
    leg: type = module.Leg
    return leg


@pytest.fixture
def cache() -> Iterator[runcache.MethodExec]:
    was_installed = runcache.installed() is not None
    runcache.install()
    hook = runcache.method_exec()
    assert hook is not None
    yield hook
    if not was_installed:
        runcache.uninstall()


def test_classes_outside_the_package_are_left_to_python(
    cache: runcache.MethodExec, monkeypatch: pytest.MonkeyPatch
) -> None:
    before = (dict(cache.cache.tables["methods"]), cache.hits, cache.misses)
    leg = _define("elsewhere.records", monkeypatch)
    assert leg(1.0) == leg(1.0) and repr(leg(2.0)) == "Leg(depth=2.0, speed=1.5, names=())"
    assert (dict(cache.cache.tables["methods"]), cache.hits, cache.misses) == before


def test_a_cached_class_behaves_as_one_python_compiled(
    cache: runcache.MethodExec, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The same class text through the cache (a miss, then a hit), through the builtin
    ``exec`` alone, and passed through the installed cache as another package's."""
    misses = cache.misses
    first = _define("compiler.runcache_probe", monkeypatch)
    assert cache.misses > misses
    hits = cache.hits
    cached = _define("compiler.runcache_probe", monkeypatch)
    assert cache.hits > hits
    with monkeypatch.context() as without_cache:
        without_cache.delattr(dataclasses, "exec")
        plain = _define("elsewhere.probe", monkeypatch)
    passed_through = _define("elsewhere.probe", monkeypatch)
    for method in ("__init__", "__repr__", "__eq__", "__hash__", "__setattr__", "__delattr__"):
        code = getattr(plain, method).__code__
        assert getattr(first, method).__code__ == code == getattr(cached, method).__code__
        assert getattr(passed_through, method).__code__ == code
    leg = cached(10.0)
    assert repr(leg) == "Leg(depth=10.0, speed=1.5, names=())"
    assert leg == cached(10.0) and hash(leg) == hash(cached(10.0)) and leg != first(10.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        leg.depth = 3.0


def test_an_unwritable_cache_is_no_error(
    cache: runcache.MethodExec, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("not a directory", encoding="utf-8")
    monkeypatch.setattr(cache.cache, "path", blocker / "auvc-runcache.marshal")
    monkeypatch.setattr(cache.cache, "unsaved", True)
    monkeypatch.setattr(sys, "dont_write_bytecode", False)
    runcache.save()  # NotADirectoryError inside: swallowed, tried again next run
    assert cache.cache.unsaved
    assert blocker.read_text(encoding="utf-8") == "not a directory"


def test_a_cache_another_interpreter_wrote_is_discarded(tmp_path: Path) -> None:
    env = _environment(tmp_path)
    path = Path(str(_probe(env)["path"]))
    magic, _version, tables = marshal.loads(path.read_bytes())
    path.write_bytes(marshal.dumps((magic, "3.11.0 (another build)", tables)))
    assert _probe(env)["misses"] > 100


_TOML = 'name = "probe"\n[limits]\nmax_depth = 100.0\nmodes = ["Auto", "Photo"]\n'


def test_a_remembered_toml_table_is_a_fresh_copy(cache: runcache.MethodExec) -> None:
    tables = cache.cache.tables["toml"]
    tables.pop(_TOML, None)
    first = toml_input.parse(_TOML)
    assert _TOML in tables
    first["limits"]["max_depth"] = -1.0  # a caller may change what it was given
    second = toml_input.parse(_TOML)
    assert second == {"name": "probe", "limits": {"max_depth": 100.0, "modes": ["Auto", "Photo"]}}
    assert second is not first


def test_what_marshal_cannot_keep_and_what_fails_is_not_remembered(
    cache: runcache.MethodExec,
) -> None:
    tables = cache.cache.tables["toml"]
    dated = "date = 2026-12-17T10:00:00Z\n"
    assert toml_input.parse(dated)["date"].year == 2026
    assert dated not in tables
    for broken in ("a = [1,\n", "a = " + "[" * 20 + "]" * 20 + "\n"):
        with pytest.raises((toml_input.TOMLDecodeError, toml_input.TooDeep)):
            toml_input.parse(broken)
        assert broken not in tables


def test_a_profile_verdict_is_remembered_and_a_rejection_never(
    cache: runcache.MethodExec, tmp_path: Path
) -> None:
    verdicts = cache.cache.tables["valid"]
    verdicts.clear()
    profile, diagnostics = load_profile("generic")
    assert profile is not None and not diagnostics
    assert len(verdicts) == 1
    broken = tmp_path / "broken.toml"
    broken.write_text('extends = "generic"\nname = "broken"\n[limits]\nmax_depth = "deep"\n')
    for _ in range(2):  # the second load is not answered from the cache
        profile, diagnostics = load_profile(str(broken))
        assert profile is None and any(d.code.startswith("AUV44") for d in diagnostics)
    assert len(verdicts) == 1


def test_nothing_is_kept_without_install() -> None:
    if runcache.installed() is not None:
        pytest.skip("an earlier test of this process installed the cache")
    assert runcache.lookup("toml", _TOML) is None
    assert runcache.verdict_key("jsonschema_rs", Path(__file__), {"a": 1}) is None
    toml_input.parse(_TOML)
    assert runcache.installed() is None


def test_a_clean_small_lint_loads_neither_validator_nor_toml_parser(tmp_path: Path) -> None:
    """The point of it all: what a second ``auvc lint`` of a small clean file imports."""
    probe = (
        "import contextlib, io, json, sys\n"
        "from compiler.cli.main import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        f"    code = main(['lint', '--isolated', {str(SMALL)!r}])\n"
        "print(json.dumps([code, sorted(m for m in sys.modules if m.split('.')[0] in "
        "('jsonschema_rs', 'tomllib', 'email', 'socket'))]))\n"
    )
    env = _environment(tmp_path)
    runs = [_probe(env, probe) for _ in range(2)]
    assert runs[0][0] == runs[1][0] == 0
    assert "jsonschema_rs" in runs[0][1] and "tomllib" in runs[0][1]  # the first run's work
    assert runs[1][1] == []


def test_a_table_past_its_bound_keeps_what_the_run_used(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    stale = {f"old {i}": b"x" for i in range(runcache._MAX_ENTRIES["toml"] + 1)}
    cache = runcache.RunCache(tmp_path / "auvc-runcache.marshal", {"toml": stale})
    assert cache.get("toml", "old 3") == b"x"
    cache.put("toml", "new", b"y")
    monkeypatch.setattr(runcache, "installed", lambda: cache)
    monkeypatch.setattr(sys, "dont_write_bytecode", False)
    runcache.save()
    assert not cache.unsaved
    assert runcache._load(cache.path)["toml"] == {"old 3": b"x", "new": b"y"}


def test_a_verdict_key_names_the_value_the_schema_and_the_validator(
    cache: runcache.MethodExec, tmp_path: Path
) -> None:
    schema = tmp_path / "schema.json"
    schema.write_text("{}", encoding="utf-8")
    first = runcache.verdict_key("jsonschema_rs", schema, {"a": 1, "b": [1.0, True]})
    assert first is not None
    assert first == runcache.verdict_key("jsonschema_rs", schema, {"b": [1.0, True], "a": 1})
    assert first != runcache.verdict_key("jsonschema_rs", schema, {"a": 1, "b": [1, True]})
    assert first != runcache.verdict_key("jsonschema_rs", schema, {"a": 1, "b": [1.0, 1]})
    schema.write_text('{"type": "object"}', encoding="utf-8")  # the schema was edited
    assert first != runcache.verdict_key("jsonschema_rs", schema, {"a": 1, "b": [1.0, True]})
    assert runcache.verdict_key("no_such_validator_module", schema, {}) is None
    assert runcache.verdict_key("jsonschema_rs", tmp_path / "missing.json", {}) is None
    assert runcache.verdict_key("jsonschema_rs", schema, {"when": object()}) is None
