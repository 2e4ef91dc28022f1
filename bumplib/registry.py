"""The registry of papers: one record per reproduced paper (plus the primer and ISO 2631).

Everything that lists the papers reads :data:`PAPERS`: the claims ledger (headings of
``REPRODUCTION.md``), :func:`bumplib.models.available`, the reproduction package
:mod:`bumplib.papers` and the tests (one parametrised errata test over every paper).  A
model declaration refers to its record as ``PAPER = registry.paper("<id>")``.

Adding a paper: add a :class:`Paper` here, a declaration ``bumplib/models/<model>.py``, its
reproduction code ``bumplib/papers/<id>.py``, ``data/params/<params>.toml``,
``data/errata/<id>.csv`` and the notebook.  The registry imports nothing heavy, so the ledger
and the tests can read it without building any model.
"""
from __future__ import annotations

from dataclasses import dataclass
from importlib import import_module
from pathlib import Path

from .paths import data_dir, repo_root


@dataclass(frozen=True)
class Paper:
    """One reproduced paper (or the primer / a worked example) and where its pieces live."""

    #: names the claims file ``results/claims/<id>.csv`` and the figure folder
    id: str
    #: the heading in ``REPRODUCTION.md``
    title: str
    #: the full reference
    citation: str
    #: the notebook's file name in ``notebooks/``
    notebook: str
    #: the declaration module ``bumplib.models.<model>`` (None: no model of its own)
    model: str | None = None
    #: the modules of :mod:`bumplib.papers` with its scenarios, runs, tables and figures
    reproduction: tuple[str, ...] = ()
    #: the parameter set ``data/params/<params>.toml``
    params: str | None = None
    #: ``"<module>.<function>"`` of :mod:`bumplib.papers`: a further term-by-term diff the
    #: errata table covers besides the equations of motion (Atepor 2020: the slow flow)
    errata_extra: str | None = None

    @property
    def errata_file(self) -> Path | None:
        """``data/errata/<id>.csv`` (the curated errata table), None if the paper has none."""
        path = data_dir() / "errata" / f"{self.id}.csv"
        return path if path.exists() else None

    @property
    def assumptions_file(self) -> Path | None:
        """``data/assumptions/<id>.csv``: every choice the reproduction made, cited by the claims
        ledger (``depends_on``, ``used_for``) and the TOML's ``[assumptions]``; None if the
        paper has none (:mod:`bumplib.assumptions`)."""
        path = data_dir() / "assumptions" / f"{self.id}.csv"
        return path if path.exists() else None

    @property
    def notebook_file(self) -> Path:
        return repo_root() / "notebooks" / self.notebook

    def model_module(self):
        """The declaration module ``bumplib.models.<model>`` (imported on first use)."""
        if self.model is None:
            raise ValueError(f"{self.id!r} has no model of its own")
        return import_module(f"bumplib.models.{self.model}")


PAPERS: dict[str, Paper] = {p.id: p for p in (
    Paper("quarter_car", "Primer: quarter car (textbook)",
          "Textbook 2-DoF quarter car: Gillespie, Fundamentals of Vehicle Dynamics, 1992, "
          "ch. 5; Wong, Theory of Ground Vehicles, ch. 7",
          "00_primer_quarter_car.ipynb", model="quarter_car", params="quarter_car"),
    Paper("viet_dung_2025",
          "Viet Dung, Macko, Ba Ngoc 2025 — 8-DoF full car + seat over staggered bumps",
          "B. Viet Dung, M. Macko, D. Ba Ngoc, \"Investigation of Vehicle Vibrations During "
          "Traversal of Speed Bumps\", Advances in Military Technology 20(2), 2025, "
          "pp. 601-619, DOI 10.3849/aimt.02031",
          "01_viet_dung_2025_full_car_8dof.ipynb", model="viet_dung_2025",
          params="viet_dung_2025", reproduction=("viet_dung_2025",)),
    Paper("comsol_full_car", "COMSOL full-car ride-comfort paper (seed 001) — 8-DoF with seat",
          "\"The Effect of Road Profile on the Performance of a Full Car Suspension Model Ride "
          "Comfort\" (seed 001, shared/seeds/001_34ed1d6a28b43e12.txt)",
          "02_comsol_full_car_ride_comfort.ipynb", model="comsol_full_car",
          params="comsol_full_car", reproduction=("comsol_full_car",)),
    Paper("skoda_half_car", "Skoda half car with Muksian–Nash passenger (seed 002) — 12 DoF",
          "\"Preliminary studies of vertical acceleration of a passenger car passing through "
          "the speed bump for various driving speeds\" (seed 002; authors, year and venue are "
          "not in the seed text)",
          "03_skoda_half_car_passenger.ipynb", model="skoda_half_car", params="skoda_half_car",
          reproduction=("skoda_half_car",)),
    Paper("atepor_2020", "Atepor 2020 — nonlinear quarter car, three Ghanaian humps",
          "L. Atepor, \"A Comparative Study of Nonlinear Dynamics of a Quarter-Car Model "
          "Excited by Three Types of Humps/Bumps used in Ghana\", American Journal of "
          "Engineering Research (AJER) 9(8), 2020, pp. 186-193",
          "04_atepor_2020_nonlinear_quarter_car.ipynb", model="atepor_2020",
          params="atepor_2020", reproduction=("atepor_2020", "atepor_2020_mms"),
          errata_extra="atepor_2020_mms.eta_diff"),
    Paper("singh_2023", "Singh & Singh 2023 — 7-DoF full car on rural-road bumps",
          "M. K. Singh, B. R. Singh, \"Analysis and Design of Light Vehicles for Rural Roads "
          "Considering Vibration and Its Performance\", International Journal of Intelligent "
          "Systems and Applications in Engineering (IJISAE), 2023",
          "05_singh_2023_seven_dof_rural_roads.ipynb", model="singh_2023",
          params="singh_2023", reproduction=("singh_2023", "singh_2023_claims")),
    Paper("iso2631", "ISO 2631-1 comfort evaluation (worked example)",
          "ISO 2631-1:1997, Mechanical vibration and shock — Evaluation of human exposure to "
          "whole-body vibration — Part 1: General requirements",
          "06_iso2631_comfort.ipynb"),
    Paper("your_recording", "Your own recording: a car identified from one bump crossing",
          "bumplib's own worked example (notebook 07): any supported phone export, the "
          "equivalent quarter car of bumplib.identify, ISO 2631-1:1997",
          "07_your_recording.ipynb"),
    Paper("bump_map", "Sweeps at scale: a 10⁵-case bump-design map (worked example)",
          "bumplib worked example (notebook 08): bumplib.bump_map over the linear models of "
          "bumplib.models; no published numbers",
          "08_sweeps_at_scale.ipynb"),
)}


def paper(paper_id: str) -> Paper:
    """The record of ``paper_id``; a clear error listing the registered ids otherwise."""
    try:
        return PAPERS[paper_id]
    except KeyError:
        raise KeyError(f"no paper {paper_id!r} in the registry; registered: "
                       f"{list(PAPERS)}") from None


def with_model() -> list[Paper]:
    """The records that have a model declaration, in registry order."""
    return [p for p in PAPERS.values() if p.model is not None]


def with_errata() -> list[Paper]:
    """The records with a model and a curated errata table (the papers proper)."""
    return [p for p in with_model() if p.errata_file is not None]


__all__ = ["PAPERS", "Paper", "paper", "with_errata", "with_model"]
