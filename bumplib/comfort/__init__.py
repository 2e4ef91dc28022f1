"""ISO 2631-1 whole-body vibration: frequency weightings, r.m.s., MTVV, VDV, comfort, jerk.

Every metric takes the *unweighted* acceleration (m/s²) and weights it itself, so nobody
weights twice::

    acc (pandas Series indexed by t in s, or DataFrame of ax/ay/az or *_ddot columns)
      │  weight(acc, name)      Wk (vertical z), Wd (horizontal x, y), Wf (motion sickness)
      ▼
    a_w(t) ──► rms (a_w) · running_rms / mtvv · vdv · crest_factor · total_value
                     └──► evaluate / summary: the one evaluation rule (Annex C labels)

The default weighting follows the axis told by the signal's name (``ax``/``ay``/``x_ddot``:
Wd; anything else: Wk, the vertical case); pass ``weighting="Wk" | "Wd" | "Wf"`` to choose,
or ``weighting=False`` for a signal that must be evaluated as given (already weighted, or an
unweighted r.m.s.).

The package is split by concept; every name is available as ``bumplib.comfort.<name>``:

* :mod:`~bumplib.comfort.signals` — sampling checks, resampling, axis names;
* :mod:`~bumplib.comfort.filters` — the weightings Wk, Wd, Wf (ISO 2631-1 Annex A) and their
  time-domain realisation (exact FFT or causal bilinear filter), with measured errors;
* :mod:`~bumplib.comfort.metrics` — a_w, running r.m.s., MTVV, VDV, crest factor, total
  value, jerk (ISO 2631-1 §6);
* :mod:`~bumplib.comfort.evaluation` — the evaluation rule every notebook uses (a_w over a
  stated record; MTVV/VDV decide when the crest factor or the ratios say the basic method
  underestimates) and Annex C's comfort reactions.
"""
from .evaluation import (
    COMFORT_BANDS,
    CREST_FACTOR_LIMIT,
    MTVV_RATIO_LIMIT,
    SUMMARY_COLUMNS,
    VDV_RATIO_LIMIT,
    basic_method_adequate,
    comfort_labels,
    comfort_reaction,
    crop,
    evaluate,
    summary,
)
from .filters import (
    BILINEAR_FACTOR,
    PAD_TIME_CONSTANTS,
    WEIGHTINGS,
    ShortRecordWarning,
    Weighting,
    bilinear_error,
    get_weighting,
    weight,
    weighting,
)
from .metrics import (
    AXIS_FACTORS,
    crest_factor,
    jerk,
    mtvv,
    rms,
    running_rms,
    total_value,
    vdv,
)
from .signals import (
    SAMPLING_TOLERANCE,
    SamplingError,
    axis_of,
    default_weighting,
    resample,
    sample_rate,
)

__all__ = ["AXIS_FACTORS", "BILINEAR_FACTOR", "COMFORT_BANDS", "CREST_FACTOR_LIMIT",
           "MTVV_RATIO_LIMIT", "PAD_TIME_CONSTANTS", "SAMPLING_TOLERANCE", "SUMMARY_COLUMNS",
           "SamplingError", "ShortRecordWarning", "VDV_RATIO_LIMIT", "WEIGHTINGS", "Weighting",
           "axis_of", "basic_method_adequate", "bilinear_error", "comfort_labels",
           "comfort_reaction", "crest_factor", "crop", "default_weighting", "evaluate",
           "get_weighting", "jerk", "mtvv", "resample", "rms", "running_rms", "sample_rate",
           "summary", "total_value", "vdv", "weight", "weighting"]
