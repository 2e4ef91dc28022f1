"""Virtual test drives that write smartphone-style recordings (labelled synthetic).

No public recording with a permissive licence, known speed and known bump geometry exists,
so ``data/measured`` ships recordings generated here.  They are **synthetic**: every file name
ends in ``.synthetic.<ext>``, every sidecar says ``"source": "synthetic"`` and every plot
legend says so (``Recording.label``).  They exist to exercise the readers and the notebooks'
overlay cells, and to show what a real recording looks like; they validate nothing.

The vehicle is deliberately *not* any notebook's linear model::

                 phone ▫        occupant: head  m_h
                               k_th, c_th │
          ┌────────────────────────────────┤ torso  m_t
          │  body m_s, I_y, I_x    ● CG    │ k_pt, c_pt
          │  (heave z, pitch θ, roll φ)    │ pelvis m_p ── cushion k_c, c_c ── seat on body
          └──┬──────────────────────────┬──┘
   bump stop ┤ k_s  damper c(v)         ┤      (×4 corners: FL, FR, RL, RR)
             ▼ m_u                      ▼ m_u
             ○ tyre k_t, c_t, F >= 0    ○      contact over a patch l_p (enveloping)
     ════════╧════ ISO 8608 road + bump ╧══════════  →  x (forward), speed v(x)

Coordinates (from static equilibrium, SI): body heave z (up), pitch θ (nose *down* positive,
right-hand rotation about the ISO 8855 y axis, which points left), roll φ (left side up
positive), four wheel heaves z_u,i, pelvis z_p, torso z_t, head z_h.  A body point at
(x_i, y_i) from the CG moves by z − x_i θ + y_i φ.

Nonlinearities: tyres that lose contact (the total tyre force F0 + k_t Δ + c_t Δ̇ cannot pull,
where F0 is the static load), progressive bump and rebound stops (F = k_1 δ + k_3 δ³ beyond a
clearance), asymmetric digressive dampers (rebound ≈ 2.5 × bump, slope × 0.4 above a knee
velocity), tyre enveloping (the road under a tyre is the mean over its contact patch,
``Profile.enveloped``).  The speed follows Viet Dung 2025 Eq. (13) applied to the rise of the
centre of gravity, v(x)² = v0² − 2 g z_G(x) with z_G the static rigid-body CG lift over the
(enveloped) road (Eqs (14)–(15) then give the loss at the top:
:func:`bumplib.roads.speed_at_top`), plus a
slow random speed modulation by the driver; engine vibration (2nd engine order) and steering
wander (lateral acceleration v ψ̇) make x and y non-zero.  Integrated with fixed-step RK4 at
2 ms (all runs batched into one array), deterministic.

Sensor model (a typical MEMS accelerometer in a phone): mount tilt/yaw/roll, the mount's
compliance (a phone lying on a cushion or in a tray is loose: the mount cannot pull it down, so
it flies when the body drops faster than gravity and lands again), gravity, bias,
scale error, white noise of a given noise density, digital low-pass, quantisation of a 16-bit
±8 g range, ~100 Hz sampling with clock-rate error, timestamp jitter and rare dropped samples.

Parameter sources (plausible values, never tuned to a paper's result):
  [Gillespie]  T. D. Gillespie, Fundamentals of Vehicle Dynamics, SAE 1992, Ch. 6 (ride rates
               giving 1.0–1.5 Hz body bounce, rear slightly stiffer; damping ratio 0.2–0.4).
  [Dixon]      J. C. Dixon, The Shock Absorber Handbook, 2nd ed., Wiley 2007 (rebound/bump
               force ratio typically 2–3; digressive valving; bump stops).
  [Pacejka]    H. B. Pacejka, Tire and Vehicle Dynamics, 3rd ed. 2012 (passenger tyre radial
               stiffness 150–300 kN/m; contact length 0.10–0.20 m).
  [Toyota]     Toyota RAV4 2019 specifications: wheelbase 2.690 m, track ≈ 1.61 m,
               curb mass 1540–1700 kg.
  [Skoda]      the test car's data in the Skoda paper (seed 002), Tab. 1: mass 1095 kg,
               wheelbase 2.462 m, axle loads 6.786 / 4.524 kN; Tab. 3: passenger seat
               L_4 = 1.005 m behind the CG (vehicle data, not results).
  [ISO5982]    ISO 5982:2001 and Rakheja et al., Int. J. Ind. Ergon. 40 (2010) 710–732:
               seated-human principal resonance 4–6 Hz; head transmissibility peak near it.
  [BMI160]     Bosch BMI160 data sheet (noise density 180 µg/√Hz, zero-g offset ±40 mg,
               16-bit output); ST LSM6DS3 (90 µg/√Hz) — phones use parts like these.
  [Stisen]     A. Stisen et al., "Smart devices are different", SenSys 2015 (sampling-rate
               deviations, timestamp jitter and missing samples across phones).
  [ISO8608]    ISO 8608:2016 road classes A/B (via ``bumplib.roads.iso8608``).
  [calibrated] the SUV's jounce clearance, which no source gives: chosen openly (0.085 m)
               by a stated rule from a sweep of its plausible range against the Viet Dung
               semi-sine row, which is then marked ``"status": "calibrated"`` (not evidence);
               the same rule found no plausible ramp/plateau split of the Viet Dung test
               trapezoid that brings its row inside (0.05 m ramps kept); :mod:`.calibration`.

Regenerate every shipped file with ``python -m bumplib.synthetic`` (writes only the
``*.synthetic.*`` files and their sidecars in ``data/measured``).

Modules: :mod:`.vehicle` (the car, the occupant, the batched equations and integrator),
:mod:`.calibration` (the openly calibrated inputs, their rule and sweeps),
:mod:`.comparison` (the published ranges and each row's verdict),
:mod:`.drive` (road, bump and tyre enveloping, speed), :mod:`.sensor` (mounting, specific
force, the phone's measurement chain), :mod:`.scenarios` (the shipped runs) and
:mod:`.writers` (the app formats and sidecars).
"""
from __future__ import annotations

from pathlib import Path

from .. import files
from ..constants import STANDARD_GRAVITY as G0
from .drive import Drive, make_drive, wheel_centre_path
from .scenarios import SEAT_REAR_LEFT, SEAT_REAR_RIGHT, Scenario, scenarios, simulate_all
from .sensor import (
    MEMS,
    PHONE_FROM_SENSOR,
    Sensor,
    forward_axis,
    measure,
    mount_matrix,
    sample_times,
    specific_force,
)
from .vehicle import DT, LIGHT, SETTLE, SMALL, SUV, Batch, Occupant, Vehicle, integrate
from .writers import (
    APP,
    EXT,
    GENERATOR,
    LICENCE,
    VERSION,
    render,
    sidecar,
    write_generic,
    write_phyphox,
    write_phyphox_zip,
    write_physics_toolbox,
    write_sensor_logger,
    write_sensorlog,
)


def generate(out_dir, scs=None) -> list[Path]:
    """Simulate every scenario and write its files into ``out_dir``; returns the paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for res in simulate_all(scs):
        for name, data in render(res).items():
            paths.append(files.write_bytes(out_dir / name, data))
    return paths


def shipped_files(directory) -> list[Path]:
    """The synthetic data files and their sidecars in ``directory``."""
    d = Path(directory)
    data = sorted(d.glob("*.synthetic.*"))
    return data + sorted(d / (p.name.split(".")[0] + ".json") for p in data)


def compare_dirs(a, b) -> list[str]:
    """Names of synthetic files that differ (or are missing) between two directories."""
    a, b = Path(a), Path(b)
    names = sorted({p.name for p in shipped_files(a)} | {p.name for p in shipped_files(b)})
    bad = []
    for n in names:
        pa, pb = a / n, b / n
        if not (pa.exists() and pb.exists()) or pa.read_bytes() != pb.read_bytes():
            bad.append(n)
    return bad


def main(argv=None):
    """Command line: ``python -m bumplib.synthetic [OUT_DIR]`` (default: ``data/measured``)."""
    import argparse

    from ..paths import measured_dir

    parser = argparse.ArgumentParser(prog="python -m bumplib.synthetic",
                                     description="regenerate the synthetic recordings")
    parser.add_argument("out_dir", nargs="?", type=Path, default=None,
                        help="folder to write to (default: data/measured of the repository)")
    out = parser.parse_args(argv).out_dir or measured_dir()
    paths = generate(out)
    total = sum(p.stat().st_size for p in paths)
    print(f"wrote {len(paths)} files ({total / 1e6:.2f} MB) to {out}")

__all__ = ["APP", "Batch", "DT", "Drive", "EXT", "G0", "GENERATOR", "LICENCE", "LIGHT", "MEMS",
           "Occupant", "PHONE_FROM_SENSOR", "SEAT_REAR_LEFT", "SEAT_REAR_RIGHT", "SETTLE",
           "SMALL", "SUV", "Scenario", "Sensor", "VERSION", "Vehicle",
           "compare_dirs", "forward_axis", "generate", "integrate", "main", "make_drive",
           "measure", "mount_matrix", "render", "sample_times", "scenarios", "shipped_files",
           "sidecar", "simulate_all", "specific_force", "wheel_centre_path", "write_generic",
           "write_phyphox", "write_phyphox_zip", "write_physics_toolbox", "write_sensor_logger",
           "write_sensorlog"]
