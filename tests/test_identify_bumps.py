"""The identification's second measured accuracy, for speed bumps and humps
(bumplib.identify.ACCURACY_BUMPS, bumplib.synthetic.cases.bump_case), on its held-out seeds.

Apart from tests/test_identify.py so that the two run side by side under pytest-xdist.
"""
import pandas as pd

from bumplib import identify as idf
from bumplib import validation as val
from bumplib.synthetic import cases


def test_the_bumps_accuracy_covers_its_test_drives():
    """The same for the speed bumps and humps (ACCURACY_BUMPS, cases.bump_case): on 24 seeds it
    was not measured on, run once after it was fixed, within it in at least 18 of 24 per
    quantity and estimator.  Measured (that one run): one frequency 20 / 20 / 21 of 24 within
    the frequency / damping ratio / speed accuracy, two frequencies 21 / 22 / 23."""
    errors = val.identification_errors(val.BUMP_TEST_SEEDS, case=cases.bump_case)
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        print(errors[[f"{k} err %" for k in val.QUANTITIES] + ["warned"]].round(2))
    for name in val.ESTIMATORS:
        tab, acc = errors.xs(name, level="estimator"), idf.ACCURACY_BUMPS[name]
        for k in val.QUANTITIES:
            inside = int((tab[f"{k} err %"].abs() <= 100 * acc[k]).sum())
            print(f"{name}: {k} within ±{100 * acc[k]:.3g} % in {inside} of {len(tab)}")
            assert inside >= 18, (name, k, inside)
