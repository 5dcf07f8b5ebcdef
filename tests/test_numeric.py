"""ddmr.numeric and its disk cache (ddmr.source_cache): a warm entry is used without a
symbolic build; a corrupt, stale or damaged one is rebuilt and never used; concurrent writers
leave a whole file; only an entry the current user alone can write is executed; where the cache
is and how it is turned off.  numeric.function_of, the route from any other expression to numbers.
"""
import errno
import json
import math
import os
import pathlib
import pwd
import stat

import numpy as np
import pytest

from ddmr import TABLE_I, control, kinematics, numeric, source_cache
from ddmr.symbols import GAINS

CONFIG = ("corrected", "corrected", "C", "numpy")


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("DDMR_CACHE_DIR", str(tmp_path))
    numeric.loop_functions.cache_clear()
    yield tmp_path
    numeric.loop_functions.cache_clear()


def _entry(cache):
    return cache / ("-".join(CONFIG) + ".json")


def _stage_value(functions):
    args = functions.arguments(TABLE_I).stage
    return functions.stage(0.1, 0.2, 0.3, 1.0, 0.5, 0.0, 0.0, -1.0, 2.0, 3.0, 0.0, 1.0, *args)


def _builds(monkeypatch):
    calls = []
    original = numeric._generate

    def counting(*config):
        calls.append(config)
        return original(*config)
    monkeypatch.setattr(numeric, "_generate", counting)
    return calls


def test_a_warm_entry_is_used_without_a_build(cache, monkeypatch):
    first = _stage_value(numeric.loop_functions(*CONFIG))
    assert json.loads(_entry(cache).read_text())["key"] == numeric.source_key()
    numeric.loop_functions.cache_clear()
    calls = _builds(monkeypatch)
    assert _stage_value(numeric.loop_functions(*CONFIG)) == first
    assert calls == []


@pytest.mark.parametrize("damage", ["{not json", '{"key": "other", "sources": {}}', "stale", "raises"])
@pytest.mark.slow
def test_a_bad_entry_is_rebuilt_and_never_used(cache, monkeypatch, damage):
    expected = _stage_value(numeric.loop_functions(*CONFIG))
    entry = json.loads(_entry(cache).read_text())
    if damage == "stale":                      # written by other sources
        entry["key"] = "0" * 32
        damage = json.dumps(entry)
    elif damage == "raises":                   # the right key, but source that fails
        entry["sources"]["stage"] = "raise RuntimeError('damaged')\n"
        damage = json.dumps(entry)
    _entry(cache).write_text(damage)
    numeric.loop_functions.cache_clear()
    calls = _builds(monkeypatch)
    assert _stage_value(numeric.loop_functions(*CONFIG)) == expected
    assert len(calls) == 1                                        # rebuilt ...
    assert json.loads(_entry(cache).read_text())["key"] == numeric.source_key()   # ... and mended


def test_the_cache_can_be_turned_off(cache, monkeypatch):
    monkeypatch.setenv("DDMR_CACHE", "off")
    numeric.loop_functions(*CONFIG)
    assert not any(cache.iterdir())


@pytest.mark.slow
def test_concurrent_writers_leave_a_whole_entry(cache):
    # writers rename whole temporary files onto the entry; a reader in between never sees half
    import threading
    numeric.loop_functions(*CONFIG)
    entry = _entry(cache)
    good = json.loads(entry.read_text())
    sources = {name: text * 20 for name, text in good["sources"].items()}   # a large entry
    seen, errors = [], []

    def write():
        for _ in range(50):
            source_cache.write_entry(entry, good["key"], sources)

    def read():
        for _ in range(200):
            try:
                seen.append(len(json.loads(entry.read_text())["sources"]))
            except ValueError as error:
                errors.append(error)

    threads = [threading.Thread(target=write) for _ in range(3)] + [threading.Thread(target=read)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert errors == [] and set(seen) == {len(sources)}
    assert [p.name for p in cache.iterdir()] == [entry.name]   # no temporary left

# --- bad input, interruptions, odd installs -----------------------------------------------------

def test_vector_field_names_the_law_argument():
    from ddmr import numeric
    with pytest.raises(ValueError, match="^law must be"):
        numeric.loop_functions(law="foo")


# --- what the cache trusts: only what the current user alone can write ------------------------

@pytest.fixture(scope="module")
def built():
    """(sources, stage value) of CONFIG built in memory, once for the tests below."""
    sources = numeric._generate(*CONFIG)
    functions = numeric.LoopFunctions(*CONFIG, **source_cache.compile_sources(sources, CONFIG[3]))
    return sources, _stage_value(functions)


def _plant(cache, marker, sources):
    """An entry with the right key and a payload in front of every source: what another user
    with the same commit can write.  The payload creates `marker` when it runs."""
    payload = f"open({str(marker)!r}, 'w').close()\n"
    entry = {"key": numeric.source_key(), "sources": {n: payload + s for n, s in sources.items()}}
    _entry(cache).write_text(json.dumps(entry))
    return _entry(cache)


def test_a_planted_entry_in_a_private_folder_is_run(cache, tmp_path_factory, built):
    # the control of the tests below: the planted entry is one the cache accepts when it is yours
    marker = tmp_path_factory.mktemp("marker") / "ran"
    _plant(cache, marker, built[0])
    assert _stage_value(numeric.loop_functions(*CONFIG)) == built[1]
    assert marker.exists()


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() != 0,
                    reason="giving a file to another user needs root")
def test_an_entry_owned_by_another_user_is_ignored_and_rebuilt(cache, monkeypatch, tmp_path_factory,
                                                               built):
    marker = tmp_path_factory.mktemp("marker") / "ran"
    entry = _plant(cache, marker, built[0])
    other = _other_uid()
    os.chown(entry, other, -1)
    calls = _builds(monkeypatch)
    with pytest.warns(UserWarning, match=rf"cache entry .*{entry.name}: it is owned by uid {other}"):
        assert _stage_value(numeric.loop_functions(*CONFIG)) == built[1]
    assert not marker.exists() and len(calls) == 1
    assert entry.stat().st_uid == os.getuid()     # replaced by the user's own entry


def _other_uid():
    try:
        return pwd.getpwnam("nobody").pw_uid
    except KeyError:
        return 65534


@pytest.mark.parametrize("mode", [0o777, 0o775, 0o757, 0o1777], ids=oct)
def test_a_folder_others_can_write_is_neither_read_nor_written(cache, tmp_path_factory, built, mode):
    marker = tmp_path_factory.mktemp("marker") / "ran"
    entry = _plant(cache, marker, built[0])
    before = entry.read_bytes()
    cache.chmod(mode)
    try:
        with pytest.warns(UserWarning, match=rf"cache folder {cache}: it is writable by"):
            assert _stage_value(numeric.loop_functions(*CONFIG)) == built[1]
    finally:
        cache.chmod(0o700)
    assert not marker.exists()
    assert entry.read_bytes() == before and [p.name for p in cache.iterdir()] == [entry.name]


def test_an_entry_others_can_write_is_ignored(cache, tmp_path_factory, built):
    marker = tmp_path_factory.mktemp("marker") / "ran"
    _plant(cache, marker, built[0]).chmod(0o666)
    with pytest.warns(UserWarning, match="cache entry .*writable by group and others"):
        assert _stage_value(numeric.loop_functions(*CONFIG)) == built[1]
    assert not marker.exists()


def test_the_cache_folder_is_created_private(tmp_path, monkeypatch):
    folder = tmp_path / "new" / "ddmr"
    monkeypatch.setenv("DDMR_CACHE_DIR", str(folder))
    numeric.loop_functions.cache_clear()
    numeric.loop_functions(*CONFIG)
    numeric.loop_functions.cache_clear()
    assert stat.S_IMODE(folder.stat().st_mode) == 0o700 and _entry(folder).exists()


# --- where the cache is, and how it is turned off ------------------------------------------------

def test_a_tilde_in_the_cache_dir_is_the_home_folder(tmp_path, monkeypatch):
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    monkeypatch.setenv("DDMR_CACHE_DIR", "~/c")
    monkeypatch.chdir(tmp_path)
    assert numeric.cache_dir() == tmp_path / "home" / "c"
    numeric.loop_functions.cache_clear()
    numeric.loop_functions(*CONFIG)
    numeric.loop_functions.cache_clear()
    assert _entry(tmp_path / "home" / "c").exists() and not (tmp_path / "~").exists()


def test_a_relative_cache_dir_is_refused(monkeypatch):
    monkeypatch.setenv("DDMR_CACHE_DIR", "c")
    with pytest.raises(ValueError, match="DDMR_CACHE_DIR must be an absolute path.*'c'"):
        numeric.cache_dir()


@pytest.mark.parametrize("xdg, expected", [("relative/cache", "HOME/.cache/ddmr"),
                                           ("", "HOME/.cache/ddmr"), ("/abs/cache", "/abs/cache/ddmr")])
def test_a_relative_xdg_cache_home_is_ignored(tmp_path, monkeypatch, xdg, expected):
    monkeypatch.delenv("DDMR_CACHE_DIR", raising=False)
    monkeypatch.setenv("HOME", str(tmp_path))
    monkeypatch.setenv("XDG_CACHE_HOME", xdg)
    assert numeric.cache_dir() == pathlib.Path(expected.replace("HOME", str(tmp_path)))


@pytest.mark.parametrize("switch", ["false", "none", "disable", " off", "OFF", "no", "0"])
def test_an_unknown_cache_switch_is_refused_with_the_spellings(monkeypatch, switch):
    monkeypatch.setenv("DDMR_CACHE", switch)
    with pytest.raises(ValueError, match=rf"DDMR_CACHE must be unset or one of \('on', 'off'\), "
                                         rf"got {switch!r}"):
        numeric.cache_dir()


@pytest.mark.parametrize("switch, on", [("on", True), ("", True), ("off", False)])
def test_the_documented_cache_switches(cache, monkeypatch, switch, on):
    monkeypatch.setenv("DDMR_CACHE", switch)
    numeric.loop_functions(*CONFIG)
    assert _entry(cache).exists() is on


# --- a write that fails leaves nothing behind -------------------------------------------------

def test_an_entry_path_that_is_a_folder_leaves_no_temporary(cache):
    _entry(cache).mkdir()
    numeric.loop_functions(*CONFIG)
    assert [p.name for p in cache.iterdir()] == [_entry(cache).name]


def test_a_full_disk_leaves_no_temporary(cache, monkeypatch, built):
    def full(entry, handle):
        handle.write('{"key": "')
        raise OSError(errno.ENOSPC, "No space left on device")
    monkeypatch.setattr(source_cache.json, "dump", full)
    assert _stage_value(numeric.loop_functions(*CONFIG)) == built[1]   # built in memory, used
    assert list(cache.iterdir()) == []


# --- numeric.function_of ---------------------------------------------------------------------

def test_function_of_takes_functions_of_time_and_substitutes_the_robot():
    x, y, phi = kinematics.x, kinematics.y, kinematics.phi
    function = numeric.function_of((x, y, phi), kinematics.point_positions("C")["P_L"], TABLE_I,
                                   backend="math")
    assert function(1.0, 2.0, math.pi / 2) == pytest.approx((1.0 - TABLE_I.L, 2.0), abs=1e-15)
    phis = np.array([0.0, math.pi / 2])   # numpy: arrays in, a tuple of arrays out
    left = numeric.function_of((x, y, phi), kinematics.point_positions("C")["P_L"], TABLE_I)
    assert np.allclose(np.array(left(0.0, 0.0, phis), dtype=float),
                       [[0.0, -TABLE_I.L], [TABLE_I.L, 0.0]], atol=1e-15)


def test_function_of_names_what_is_neither_an_argument_nor_a_parameter():
    V1 = control.lyapunov_V1()
    with pytest.raises(ValueError, match=r"depend on x_e and the parameters only, got phi_e, y_e$"):
        numeric.function_of([control.x_e], V1)
    with pytest.raises(ValueError, match=r"got k1 \(pass params=\.\.\.\?\)$"):   # a gain, not given
        numeric.function_of([control.x_e], GAINS[0] * control.x_e)
    with pytest.raises(ValueError, match=r"got omega\(t\)$"):   # a function of time, too
        numeric.function_of([kinematics.phi], kinematics.phi + kinematics.omega, TABLE_I)
    with pytest.raises(ValueError, match="params must be a RobotParameters"):
        numeric.function_of([control.x_e], V1, params={"L": 0.1})
    with pytest.raises(ValueError, match="backend"):
        numeric.function_of(control.ERROR_STATE[:3], V1, backend="jax")
    assert numeric.function_of(control.ERROR_STATE[:3], V1)(0.0, 2.0, math.pi) == 4.0
    assert numeric.function_of([], 3 * GAINS[0], TABLE_I)() == 3 * TABLE_I.k1
    assert numeric.function_of([], GAINS[0], TABLE_I)() == TABLE_I.k1   # a parameter alone
