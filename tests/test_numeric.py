"""Numeric models: parameter checks, frequency response, static loads, environment pins."""
import math
import re
from pathlib import Path

import numpy as np
import pytest

import bumplib as bl
from bumplib.constants import STANDARD_GRAVITY
from bumplib.numeric import ParameterError

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def p():
    return bl.load_params("quarter_car")


def test_bad_parameters_are_named(p):
    build = bl.models.quarter_car.build
    vals = dict(p)
    with pytest.raises(ParameterError, match=r"missing parameter\(s\) \['c_t'\]"):
        build({k: v for k, v in vals.items() if k != "c_t"})
    with pytest.raises(ParameterError, match=r"unknown parameter\(s\) \['k_x'\]"):
        build({**vals, "k_x": 1.0})
    with pytest.raises(ParameterError, match="'m_s' is a mass and must be > 0"):
        build({**vals, "m_s": 0.0})
    with pytest.raises(ParameterError, match="'k_s' is a stiffness and must be >= 0"):
        build({**vals, "k_s": -1.0})
    with pytest.raises(ParameterError, match="finite"):
        build({**vals, "c_s": float("nan")})
    with pytest.raises(KeyError, match="cannot replace"):
        p.replace(k_typo=1.0)


def test_linear_model_rejects_bad_matrices():
    with pytest.raises(ValueError, match="positive definite"):
        bl.LinearModel([[0.0]], [[1.0]], [[1.0]], [[1.0]])
    with pytest.raises(ValueError, match="shape"):
        bl.LinearModel(np.eye(2), np.eye(2), np.eye(3), np.ones((2, 1)))


def test_static_tyre_load_is_the_weight(p):
    m = bl.models.quarter_car.build(p)
    assert m.outputs["tyre_force"].static == pytest.approx((p["m_s"] + p["m_u"]) * STANDARD_GRAVITY)


def test_frequency_response_limits(p):
    m = bl.models.quarter_car.build(p)
    H = m.frequency_response("z_s", "r", [1e-4, 200.0])
    assert abs(H[0]) == pytest.approx(1.0, rel=1e-6)  # body follows a slow road
    assert abs(H[1]) < 1e-3                            # and filters a fast one
    # wheel-hop resonance near the second natural frequency
    f = np.linspace(5, 20, 301)
    peak = f[np.argmax(np.abs(m.frequency_response("z_u", "r", f)))]
    assert peak == pytest.approx(m.natural_frequencies_hz()[1], rel=0.15)
    # an output defined with q̈: body acceleration = -ω² body displacement
    m.add_output("acc", q_ddot=[1, 0])
    w = 2 * math.pi * 3.0
    assert m.frequency_response("acc", "r", [3.0])[0] == pytest.approx(
        -w**2 * m.frequency_response("z_s", "r", [3.0])[0])


def test_params_files_have_source_and_comments():
    for path in sorted((ROOT / "data" / "params").glob("*.toml")):
        p = bl.load_params(path.stem)
        assert p.source.get("paper") and (p.source.get("table") or p.source.get("citation")), path
        text = path.read_text().splitlines()
        assert text[0].startswith("#"), f"{path}: first line must cite the source"
        # every value line carries a comment (printed value / unit / basis)
        in_values = False
        for line in text:
            if line.strip().startswith("["):
                in_values = line.strip() == "[values]"
                continue
            if in_values and "=" in line and not line.strip().startswith("#"):
                assert "#" in line, f"{path}: value without a comment: {line!r}"


def test_environment_yml_pins_equal_requirements():
    req = {}
    for line in (ROOT / "requirements.txt").read_text().splitlines():
        line = line.split("#")[0].strip()
        if line:
            name, ver = line.split("==")
            req[name.lower()] = ver
    env = {}
    for line in (ROOT / "environment.yml").read_text().splitlines():
        m = re.match(r"\s*-\s*([A-Za-z0-9_.-]+)=([0-9][^\s#]*)\s*$", line)
        if m and m.group(1) != "python":
            env[m.group(1).lower()] = m.group(2)
    assert env == req


def test_supported_pythons_are_the_same_everywhere():
    """pyproject.toml, environment.yml and the README name the same Python versions."""
    import tomllib
    req = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["requires-python"]
    assert req == ">=3.11,<3.14"
    assert "  - python>=3.11,<3.14" in (ROOT / "environment.yml").read_text().splitlines()
    assert "Python 3.11, 3.12 and 3.13" in (ROOT / "README.md").read_text()
