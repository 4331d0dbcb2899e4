"""Every function against the CLI's --json for the same input: equal values, bit for bit."""

import cmath
import json
import math
from collections.abc import Mapping

import pytest

import judder


@pytest.mark.parametrize(
    "speed_hz, n, extra",
    [
        (41.39, 10, {}),
        (25.0, 3, {"alpha": 1.00001, "beta": 0.99999}),
        (70.0, 20, {"sigma_range": (-0.2, 0.3)}),
    ],
)
def test_roots_document_equals_the_cli(cli, speed_hz, n, extra):
    args = ["roots", "--speed-hz", repr(speed_hz), "--hot-spots", str(n)]
    if "alpha" in extra:
        args += ["--alpha", repr(extra["alpha"]), "--beta", repr(extra["beta"])]
    if "sigma_range" in extra:
        lo, hi = extra["sigma_range"]
        args += ["--sigma-min", repr(lo), "--sigma-max", repr(hi)]
    expected = cli.json(*args)
    assert judder.roots_document(speed_hz, n, **extra) == expected


def test_roots_records_carry_the_cli_values_and_complex_modes(cli):
    expected = cli.json("roots", "--speed-hz", "41.39", "--hot-spots", "10")
    records = judder.roots(41.39, 10)
    assert len(records) == len(expected["roots"]) >= 2
    for record, root in zip(records, expected["roots"]):
        assert isinstance(record, judder.Root)
        d = record.to_dict()
        for key in ["sigma", "im", "growth_per_s", "frequency_hz", "branch"]:
            assert d[key] == root[key] == record[key] == getattr(record, key)
        assert d["phasors"] == root["mode"] == record.phasors
        assert d["mode"] == record.mode
        assert record.mode["x1"] == 1
        for name, phasor in root["mode"].items():
            z = record.mode[name]
            assert isinstance(z, complex)
            assert math.isclose(abs(z), phasor["amplitude"], rel_tol=1e-12, abs_tol=1e-300)
        cert = record.certificate
        assert cert == d["certificate"] == record["certificate"]
        assert cert["certified"] is expected["certified"] is True
        assert cert["count"] == expected["count"]
        assert cert["status"] == expected["certificate"]["status"]
        assert cert["reason"] == expected["certificate"]["reason"]
        assert record.condition is record.ill_conditioned is record.sensitivity is None


def test_root_to_dict_has_the_cli_keys_in_order(cli):
    expected = cli.json("roots", "--speed-hz", "41.39", "--hot-spots", "10")
    for record, root in zip(judder.roots(41.39, 10), expected["roots"]):
        keys = list(root)[:-1] + ["mode", "phasors", "certificate"]
        assert list(root)[-1] == "mode"
        assert list(record.to_dict()) == keys == record.keys() == list(record)
        assert type(record.to_dict()) is dict
        assert len(record) == len(keys)


def test_root_is_a_read_only_mapping():
    record = judder.roots(41.39, 10)[0]
    assert isinstance(record, Mapping)
    assert dict(record) == record.to_dict() == record
    assert dict(record.items()) == record.to_dict()
    assert record.values() == list(record.to_dict().values())
    assert "sigma" in record and "condition" not in record and 1 not in record
    for key in ["nope", "condition", "Sigma", 0]:
        with pytest.raises(KeyError):
            record[key]
    assert record.get("nope") is None and record.get("nope", 1.5) == 1.5
    assert record.get("sigma") == record.sigma
    with pytest.raises(AttributeError):
        record.sigma = 0.0
    with pytest.raises(TypeError):
        record["sigma"] = 0.0
    # Each read builds a new dict: changing one changes nothing else.
    record.mode["x1"] = 0
    record.certificate["count"] = 99
    assert record.mode["x1"] == 1 and record.certificate["count"] != 99
    again = judder.roots(41.39, 10)
    assert again[0] == record and again[1] != record
    assert repr(record).startswith("judder.Root(sigma=") and repr(record.sigma) in repr(record)


def test_roots_sensitivity_equals_the_cli(cli):
    expected = cli.json("roots", "--speed-hz", "41.39", "--hot-spots", "10", "--sensitivity")
    assert judder.roots_document(41.39, 10, sensitivity=True) == expected
    records = judder.roots(41.39, 10, sensitivity=True)
    for record, root in zip(records, expected["roots"]):
        for key in ["condition", "ill_conditioned", "sensitivity"]:
            assert record[key] == getattr(record, key) == record.to_dict()[key] == root[key]
        keys = [k for k in root if k != "mode"]
        keys.insert(keys.index("condition"), "mode")
        keys.insert(keys.index("condition"), "phasors")
        assert list(record.to_dict()) == keys + ["certificate"]


def test_parameters_from_a_dict_a_file_and_settings_equal_the_cli(cli, tmp_path):
    doc = {"mechanical": {"ki": 5e6}, "thermal": {"mu": 0.4}}
    path = tmp_path / "params.json"
    path.write_text(json.dumps(doc))
    expected = cli.json("params", "--params", path, "--set", "mechanical.co=80.5")
    assert judder.params(doc, set={"mechanical.co": 80.5}) == expected
    assert judder.params(path, set=["mechanical.co=80.5"]) == expected
    assert judder.params(str(path), set="mechanical.co=80.5") == expected
    assert judder.params() == cli.json("params")
    roots_cli = cli.json("roots", "--speed-hz", "41.39", "--hot-spots", "10", "--params", path)
    assert judder.roots_document(41.39, 10, params=doc) == roots_cli


def test_units_name_every_parameter():
    units = judder.units()
    assert units["mechanical.ki"]["unit"] == "N/m"
    keys = set(judder.params()["mechanical"]) | set(judder.params()["thermal"])
    assert {k.split(".", 1)[1] for k in units if "." in k} >= keys


def test_modes_equal_the_cli(cli):
    assert judder.modes() == cli.json("modes")
    assert judder.modes(set={"mechanical.ki": 2.5e6}) == cli.json("modes", "--set", "mechanical.ki=2.5e6")


def test_thermal_equals_the_cli(cli):
    expected = cli.json("thermal", "--speed-hz", "40", "--duration", "1")
    assert judder.thermal(speed_hz=40.0, duration_s=1.0) == expected
    expected = cli.json("thermal", "--omega", "251", "--duration", "0.5", "--refine", "2")
    assert judder.thermal(omega_rad_s=251.0, duration_s=0.5, refine=2) == expected


def test_simulate_equals_the_cli(cli):
    args = ["simulate", "--speed-hz", "41.39", "--duration", "0.6", "--hot-spots-max", "12"]
    expected = cli.json(*args)
    assert judder.simulate(41.39, duration_s=0.6, hot_spots_max=12) == expected


@pytest.mark.parametrize(
    "call, args",
    [
        (lambda: judder.roots(41.39, 0), ["roots", "--speed-hz", "41.39", "--hot-spots", "0"]),
        (lambda: judder.roots(-1.0, 10), ["roots", "--speed-hz", "-1", "--hot-spots", "10"]),
        (
            lambda: judder.roots(41.39, 10, set={"mechanical.ki": -5.0}),
            ["roots", "--speed-hz", "41.39", "--hot-spots", "10", "--set", "mechanical.ki=-5.0"],
        ),
        (
            lambda: judder.roots(41.39, 10, alpha=1.1, set={"rates.alpha": 1.2}),
            ["roots", "--speed-hz", "41.39", "--hot-spots", "10", "--alpha", "1.1", "--set", "rates.alpha=1.2"],
        ),
        (lambda: judder.modes(set={"rates.beta": 1.0}), ["modes", "--set", "rates.beta=1.0"]),
        (lambda: judder.thermal(speed_hz=40.0, duration_s=-1.0), ["thermal", "--speed-hz", "40", "--duration", "-1"]),
        (
            lambda: judder.simulate(41.39, dtv_um=0.0),
            ["simulate", "--speed-hz", "41.39", "--dtv-um", "0"],
        ),
    ],
)
def test_bad_input_raises_judder_error_with_the_cli_message(cli, call, args):
    with pytest.raises(judder.JudderError) as raised:
        call()
    assert isinstance(raised.value, ValueError)
    assert str(raised.value) == cli.error(*args)


def test_a_bad_parameter_file_raises_the_cli_message(cli, tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{"mechanical": {"kii": 5e6}}')
    with pytest.raises(judder.JudderError) as raised:
        judder.params(path)
    assert str(raised.value) == cli.error("params", "--params", path)
    with pytest.raises(judder.JudderError) as raised:
        judder.params(tmp_path / "missing.json")
    assert str(raised.value) == cli.error("params", "--params", tmp_path / "missing.json")
