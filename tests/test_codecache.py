"""The bytecode cache of auvc's dataclass methods (compiler/codecache.py).

What must hold: a class built from the cache has the very methods Python would compile
(same code, same behaviour); a second run compiles nothing; the cache is written only where
and when Python writes bytecode; a corrupt or unwritable cache costs time, never a run;
classes outside the package are left to Python.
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

import pytest

from compiler import codecache

ROOT = Path(__file__).resolve().parents[1]
SMALL = ROOT / "examples" / "sidescan_lines.geojson"

# Imports auvc's data model under the cache and prints what the cache did, and every
# generated method's code, marshalled, so two runs can be compared byte for byte.
_PROBE = """
import dataclasses, json, marshal, sys
from compiler import codecache
cache = codecache.install()
import compiler.diagnostics, compiler.ir, compiler.profiles, compiler.pipeline
codecache.save()
methods = {}
for name in ("compiler.diagnostics", "compiler.ir", "compiler.profiles", "compiler.pipeline"):
    for attr, cls in vars(sys.modules[name]).items():
        if isinstance(cls, type) and dataclasses.is_dataclass(cls) and cls.__module__ == name:
            for method in ("__init__", "__repr__", "__eq__", "__hash__", "__setattr__"):
                function = cls.__dict__.get(method)
                if function is not None and hasattr(function, "__code__"):
                    methods[f"{name}.{attr}.{method}"] = marshal.dumps(function.__code__).hex()
print(json.dumps({"hits": cache.hits, "misses": cache.misses, "methods": methods,
                  "path": str(codecache.cache_path())}))
"""


def _environment(prefix: Path, *, write: bool = True) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["PYTHONPYCACHEPREFIX"] = str(prefix)
    env["PYTHONPATH"] = str(ROOT)
    if not write:
        env["PYTHONDONTWRITEBYTECODE"] = "1"
    return env


def _probe(env: dict[str, str]) -> dict[str, object]:
    done = subprocess.run(
        [sys.executable, "-c", _PROBE],
        env=env,
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    result: dict[str, object] = json.loads(done.stdout)
    return result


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
    assert not list(tmp_path.rglob("dataclass-methods.*"))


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
    assert len(list(tmp_path.rglob("dataclass-methods.*.marshal"))) == 1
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
def cache() -> Iterator[codecache.MethodCache]:
    was_installed = codecache.installed() is not None
    yield codecache.install()
    if not was_installed:
        codecache.uninstall()


def test_classes_outside_the_package_are_left_to_python(
    cache: codecache.MethodCache, monkeypatch: pytest.MonkeyPatch
) -> None:
    before = (dict(cache.codes), cache.hits, cache.misses)
    leg = _define("elsewhere.records", monkeypatch)
    assert leg(1.0) == leg(1.0) and repr(leg(2.0)) == "Leg(depth=2.0, speed=1.5, names=())"
    assert (dict(cache.codes), cache.hits, cache.misses) == before


def test_a_cached_class_behaves_as_one_python_compiled(
    cache: codecache.MethodCache, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The same class text through the cache (a miss, then a hit), through the builtin
    ``exec`` alone, and passed through the installed cache as another package's."""
    misses = cache.misses
    first = _define("compiler.codecache_probe", monkeypatch)
    assert cache.misses > misses
    hits = cache.hits
    cached = _define("compiler.codecache_probe", monkeypatch)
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
    cache: codecache.MethodCache, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("not a directory", encoding="utf-8")
    monkeypatch.setattr(cache, "path", blocker / "dataclass-methods.marshal")
    monkeypatch.setattr(cache, "unsaved", True)
    monkeypatch.setattr(sys, "dont_write_bytecode", False)
    codecache.save()  # NotADirectoryError inside: swallowed, tried again next run
    assert cache.unsaved
    assert blocker.read_text(encoding="utf-8") == "not a directory"
