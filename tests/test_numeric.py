"""Numeric models: parameter checks, frequency response, static loads, environment pins."""
import math
import re
import warnings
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
    """environment.yml pins exactly requirements.txt plus pyproject's [cluster] extra."""
    import tomllib
    req = {}
    extra = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
        "optional-dependencies"]["cluster"]
    for line in (ROOT / "requirements.txt").read_text().splitlines() + extra:
        line = line.split("#")[0].strip()
        if line:
            name, ver = line.split("==")
            req[re.sub(r"\[.*\]", "", name).lower()] = ver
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


# --------------------------------------------------------------------------------------------
# issue 17: immutable models, plausibility checks at the edges

def test_a_model_cannot_go_stale(p):
    """The simulator caches discretisations and plans on the model, so the model is
    immutable: changing a matrix raises and says how to get the changed model, and the
    rebuilt model gives the new result (not the cached old one)."""
    m = bl.models.quarter_car.build(p)
    road = bl.roads.wheel_inputs(m, profile=bl.roads.half_sine(0.05, 1.0, x0=1.0),
                                 speed=5.0, t_end=2.0)
    before = bl.simulate(m, road, 2.0, check_tyres=False)["z_s_ddot"].abs().max()
    for change in (lambda: m.K.__imul__(2), lambda: m.K.__setitem__((0, 0), 1.0),
                   lambda: np.multiply(m.C, 2, out=m.C)):
        with pytest.raises(ValueError, match=r"in place.*immutable.*build\(p.replace\(k_s=.*"
                                             r"model.replace\(K=new_K\)"):
            change()
    for name in ("K", "M", "gravity", "outputs", "params", "system"):
        with pytest.raises(AttributeError, match=f"cannot assign '{name}'.*immutable"):
            setattr(m, name, None)
    with pytest.raises(ValueError, match="in place"):
        m.outputs["tyre_force"].rows["r"][0] = 0.0
    with pytest.raises(TypeError):
        m.outputs["x"] = None                                     # a read-only mapping
    assert np.all(m.K == bl.models.quarter_car.build(p).K)       # nothing changed
    # what changing k_s should do: rebuild, or replace the matrix
    stiff = bl.models.quarter_car.build(p.replace(k_s=2 * p["k_s"]))
    after = bl.simulate(stiff, road, 2.0, check_tyres=False)["z_s_ddot"].abs().max()
    K2 = m.K.copy()
    K2[:, :] += p["k_s"] * np.array([[1.0, -1.0], [-1.0, 1.0]])
    replaced = m.replace(K=K2)
    # the changed model no longer follows from its system and parameters
    assert replaced.params is None and replaced.system is None
    assert list(replaced.outputs) == list(m.outputs)
    renamed = m.replace(name="renamed")                          # nothing else changed
    assert renamed.params is m.params and renamed.system is m.system
    again = bl.simulate(replaced, road, 2.0, check_tyres=False)["z_s_ddot"].abs().max()
    assert after == pytest.approx(again, rel=1e-12) and abs(after / before - 1) > 0.05
    assert bl.simulate(m, road, 2.0, check_tyres=False)["z_s_ddot"].abs().max() == before
    # results computed from the arrays are plain, writable arrays
    for a in (2 * m.K, m.K @ np.ones(2), np.linalg.solve(m.K, np.ones(2)), m.K.T + 0):
        assert type(a) is np.ndarray and a.flags.writeable
    with pytest.raises(TypeError, match=r"unknown argument\(s\) \['k_s'\]"):
        m.replace(k_s=1.0)


def test_add_output_drops_the_cached_plans(p):
    m = bl.models.quarter_car.build(p)
    road = bl.roads.wheel_inputs(m, profile=bl.roads.half_sine(0.05, 1.0, x0=1.0),
                                 speed=5.0, t_end=2.0)
    m.add_output("y", q=[1.0, 0.0])
    first = bl.simulate(m, road, 2.0, outputs=["y"], check_tyres=False)["y"]
    m.add_output("y", q=[0.0, 1.0])                               # redefined: new rows
    second = bl.simulate(m, road, 2.0, outputs=["y"], check_tyres=False)["y"]
    z_u = bl.simulate(m, road, 2.0, outputs=["z_u"], check_tyres=False)["z_u"]
    assert not np.allclose(first, second)
    np.testing.assert_allclose(second, z_u, rtol=0, atol=1e-15)


def test_models_and_systems_pickle_and_stay_immutable(p):
    import pickle

    m = pickle.loads(pickle.dumps(bl.models.quarter_car.build(p)))
    with pytest.raises(ValueError, match="in place"):
        m.K[0, 0] = 1.0
    assert m.outputs["tyre_force"].static == pytest.approx((p["m_s"] + p["m_u"]) * 9.80665)
    # the model keeps its system (pickled with it) and its parameters
    assert dict(m.params) == dict(p) and m.system.name == "quarter car"
    assert m.system.T == bl.models.quarter_car.system().T
    system = bl.models.quarter_car.system()
    with pytest.raises(AttributeError):
        system.T = 0
    with pytest.raises(TypeError):
        system.outputs["extra"] = 0


def test_one_model_and_a_stack_are_evaluated_by_one_lambdified_function(p):
    """from_system and model_stack call the same lambdified system: a stack of parameter
    sets holds each set's own model (to rounding: numbers in, or arrays in)."""
    from bumplib.stacks import model_stack

    m = bl.models.viet_dung_2025.build(bl.load_params("viet_dung_2025"))
    assert m.system is bl.models.viet_dung_2025.system() and m.params is not None
    sets = {"K_1L": [1.5e4, 2.2e4], "C_a": [1500.0, 2600.0], "a_1": [1.2, 1.4]}
    stack = model_stack(m, sets)
    assert len(stack) == 2 and list(stack.outputs) == list(m.outputs)
    for i in range(2):
        one = bl.models.viet_dung_2025.build(m.params.replace(**{k: v[i] for k, v in
                                                                 sets.items()}))
        for a in ("M", "C", "K", "B_r", "B_rdot", "gravity"):
            np.testing.assert_allclose(getattr(stack, a)[i], getattr(one, a), rtol=1e-14,
                                       atol=0)
        for name, out in one.outputs.items():
            for g, row in out.rows.items():
                np.testing.assert_allclose(stack.outputs[name].rows[g][i], row, rtol=1e-14,
                                           atol=1e-300)
            assert stack.outputs[name].static[i] == pytest.approx(out.static, rel=1e-12)
    with pytest.raises(ParameterError, match=r"unknown parameter\(s\) \['k_x'\]"):
        model_stack(m, {"k_x": [1.0]})
    with pytest.raises(ParameterError, match="'K_1L' is a stiffness and must be >= 0"):
        model_stack(m, {"K_1L": [1e4, -1.0]})
    with pytest.raises(ValueError, match="no symbolic system"):
        model_stack(m.replace(K=m.K.copy()), {"K_1L": [1e4]})


def test_every_shipped_parameter_set_builds_without_warnings():
    """The ranges are generous: no shipped parameter set (nor the printed Atepor set, nor
    Viet Dung's soft seat) is called implausible."""
    models = bl.models
    sets = [("quarter_car", models.quarter_car.build),
            ("viet_dung_2025", models.viet_dung_2025.build),
            ("comsol_full_car", models.comsol_full_car.build),
            ("skoda_half_car", models.skoda_half_car.build),
            ("singh_2023", models.singh_2023.build), ("atepor_2020", models.atepor_2020.build)]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for name, build in sets:
            build(bl.load_params(name))
        at = bl.load_params("atepor_2020")
        models.atepor_2020.build(at.replace(**{k: v for k, v in at.printed.items() if k in at}))


@pytest.mark.parametrize("change, match", [
    (dict(m_s=400e3, m_u=40e3), r"'m_s' = 4e\+05 kg is above 1e\+05 kg.*in g instead of kg"),
    (dict(k_s=22.0, k_t=200.0), r"'k_s' = 22 N/m is below 100 N/m.*N/mm"),
    (dict(c_s=1.8e6), r"'c_s' = 1.8e\+06 N s/m is above 1e\+05 N s/m.*kN s/m"),
])
def test_implausible_values_warn_with_the_likely_unit_mistake(p, change, match):
    with pytest.warns(bl.PlausibilityWarning) as rec:
        bl.models.quarter_car.build(p.replace(**change))
    text = [str(w.message) for w in rec]
    assert re.search(match, text[0]), text
    if "c_s" not in change:          # the units also move the body mode to 0.035 Hz
        assert re.search(r"natural frequency 0.0354 Hz \(mostly z_s\) is below the 0.3–100 "
                         r"Hz.*g instead of kg.*N/mm", text[-1]), text
    assert all(w.filename == __file__ for w in rec)     # attributed to the caller's line


def test_geometry_mistakes_in_a_full_car():
    vd = bl.models.viet_dung_2025
    p = bl.load_params("viet_dung_2025")
    mm = {k: 1000 * p[k] for k in ("a_1", "a_2", "b_1", "b_2", "r_x", "r_y")}
    with pytest.warns(bl.PlausibilityWarning) as rec:
        vd.build(p.replace(**mm))
    text = " | ".join(str(w.message) for w in rec)
    assert "'a_1' = 1300 m is beyond ±30 m" in text and "mm or cm instead of m" in text
    assert re.search(r"natural frequency 1.1e\+03 Hz \(mostly theta\) is above.*lengths in "
                     r"mm", text)
    with pytest.warns(bl.PlausibilityWarning, match=r"0.0503 Hz \(mostly Z\) is below.*in "
                                                    r"this parameter set: a_1 = -1.3"):
        vd.build(p.replace(a_1=-1.3))
    with pytest.raises(ParameterError, match=r"K is singular: 1 mode\(s\) \(mostly theta\) "
                                             r"have no stiffness.*a_1 = 0, a_2 = 0"):
        vd.build(p.replace(a_1=0.0, a_2=0.0))


def test_no_static_equilibrium_is_an_error_not_a_number(p):
    build = bl.models.quarter_car.build
    with pytest.raises(ParameterError, match=r"K is singular.*\(mostly z_s\).*no static "
                                             r"equilibrium.*k_s = 0"):
        build(p.replace(k_s=0.0))
    with pytest.raises(ParameterError, match=r"tyre at r has no stiffness.*k_t = 0"):
        build(p.replace(k_t=0.0, c_t=0.0))
    with pytest.raises(ParameterError, match="tyre at r has no stiffness"):
        build(p.replace(k_t=0.0))                   # a damped tyre does not carry a load
    # a numpy model with gravity, directly
    with pytest.raises(ParameterError, match="K is singular"):
        bl.LinearModel(np.eye(2), np.eye(2), [[1.0, -1.0], [-1.0, 1.0]], np.ones((2, 1)),
                       gravity=[-9.8, -9.8])
    # without gravity a free mode is allowed (nothing to hold up)
    bl.LinearModel(np.eye(2), np.eye(2), [[1.0, -1.0], [-1.0, 1.0]], np.ones((2, 1)))


def test_dominant_coordinates_of_equal_modes_do_not_depend_on_the_solver():
    """Two identical wheels: their modes share one frequency, and any rotation of the two
    eigenvectors is as valid; the message names both wheels, whatever the solver picks."""
    from bumplib.plausibility import dominant

    M = np.diag([2.0, 1.0, 1.0])
    f = np.array([1.0, 10.0, 10.0])
    for angle in (0.0, 0.3, np.pi / 4):
        c, s = np.cos(angle), np.sin(angle)
        phi = np.array([[1 / np.sqrt(2), 0, 0], [0, c, -s], [0, s, c]])
        assert dominant(f, phi, M, 2, ["body", "wheel_l", "wheel_r"]) == "wheel_l, wheel_r"
        assert dominant(f, phi, M, 0, ["body", "wheel_l", "wheel_r"]) == "body"
