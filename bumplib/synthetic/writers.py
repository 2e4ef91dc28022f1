"""Writers of the recordings in the real app formats, and of their sidecars."""
from __future__ import annotations

import io
import json
import math
import zipfile

import numpy as np

from ..constants import STANDARD_GRAVITY as G0
from .comparison import published_comparison
from .scenarios import Scenario
from .sensor import forward_axis

GENERATOR = "bumplib.synthetic"
#: 1.1: Skoda seat from Tab. 3, rear sensors on the body; loose phones; 1.2: the SUV's jounce
#: clearance calibrated openly (calibration.py), every comparison row's status; the Skoda
#: threshold 0.64 m long (Tab. 2's rollover length, was its 0.50 m width); 1.3: every
#: comparison row judged under both readings of its published range, with its verdict
#: (comparison.READINGS; the recordings themselves are unchanged)
VERSION = "1.3"
LICENCE = "CC-BY-4.0"

def _phyphox_num(v: float) -> str:
    """phyphox style: 10 significant digits, exponent without sign padding (6.783000469E0)."""
    if not math.isfinite(v):
        return "NaN"
    m, e = f"{v:.9E}".split("E")
    return f"{m}E{int(e)}"


def write_phyphox(ts, a) -> str:
    lines = ['"Time (s)","Acceleration x (m/s^2)","Acceleration y (m/s^2)",'
             '"Acceleration z (m/s^2)","Absolute acceleration (m/s^2)"']
    absval = np.sqrt((a**2).sum(axis=1))
    for k in range(ts.size):
        lines.append(",".join(_phyphox_num(float(x)) for x in
                              (ts[k], a[k, 0], a[k, 1], a[k, 2], absval[k])))
    return "\n".join(lines) + "\n"


def write_phyphox_zip(ts, a, duration) -> bytes:
    device = ('"property","value"\n"version","1.1.15"\n"build","1011500"\n'
              '"fileFormat","1.15"\n"deviceModel","synthetic phone"\n'
              '"deviceBrand","bumplib"\n"deviceBoard","none"\n"deviceManufacturer","bumplib"\n'
              '"deviceBaseOS","synthetic"\n"deviceCodename","none"\n'
              '"deviceRelease","none"\n"depthFrontSensor","0"\n')
    # fictitious fixed system time (no real date is recorded for a synthetic run)
    t0 = 1735689600.0
    time_csv = ('"event","experiment time","system time","system time text"\n'
                f'"START",{_phyphox_num(0.0)},{t0:.3f},"2025-01-01 00:00:00.000 UTC+00:00"\n'
                f'"PAUSE",{_phyphox_num(duration)},{t0 + duration:.3f},'
                f'"2025-01-01 00:00:{duration:06.3f} UTC+00:00"\n')
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        for name, text in (("Raw Data.csv", write_phyphox(ts, a)),
                           ("meta/device.csv", device), ("meta/time.csv", time_csv)):
            info = zipfile.ZipInfo(name, date_time=(2025, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            zf.writestr(info, text)
    return buf.getvalue()


def write_sensorlog(ts, a, speed_t, speed_v) -> str:
    """SensorLog (iOS) wide rows; accelerations in g with the iOS sign (−specific force)."""
    cols = ["loggingTime(txt)", "loggingSample(N)", "locationTimestamp_since1970(s)",
            "locationSpeed(m/s)", "accelerometerTimestamp_sinceReboot(s)",
            "accelerometerAccelerationX(G)", "accelerometerAccelerationY(G)",
            "accelerometerAccelerationZ(G)"]
    lines = [",".join(cols)]
    t_boot = 48211.532817   # fictitious uptime at the start
    epoch0 = 1735725600.0   # fictitious fixed start 2025-01-01 10:00:00 UTC (11:00 +0100)
    v = np.interp(ts, speed_t, speed_v)
    g = -a / G0
    for k in range(ts.size):
        mm, ss = divmod(float(ts[k]), 60.0)
        stamp = f"2025-01-01 11:{int(mm):02d}:{ss:06.3f} +0100"
        kl = (k // 100) * 100  # GPS fix at 1 Hz; rows in between repeat the last fix
        lines.append(",".join([
            stamp, str(k), f"{epoch0 + ts[kl]:.3f}", f"{v[kl]:.2f}",
            f"{t_boot + ts[k]:.6f}", f"{g[k, 0]:.6f}", f"{g[k, 1]:.6f}", f"{g[k, 2]:.6f}"]))
    return "\n".join(lines) + "\n"


def write_sensor_logger(ts, a) -> str:
    """Sensor Logger TotalAcceleration.csv: time (ns since epoch), seconds_elapsed, z, y, x."""
    ns0 = 1735725600_000_000_000  # fictitious fixed start
    lines = ["time,seconds_elapsed,z,y,x"]
    for k in range(ts.size):
        ns = ns0 + int(round(ts[k] * 1e9))
        lines.append(f"{ns},{(ns - ns0) * 1e-9:.9f},{a[k, 2]:.6f},{a[k, 1]:.6f},{a[k, 0]:.6f}")
    return "\n".join(lines) + "\n"


def write_physics_toolbox(ts, a) -> str:
    lines = ["time,gFx,gFy,gFz,TgF"]
    g = a / G0
    tg = np.sqrt((g**2).sum(axis=1))
    for k in range(ts.size):
        lines.append(f"{ts[k]:.3f},{g[k, 0]:.4f},{g[k, 1]:.4f},{g[k, 2]:.4f},{tg[k]:.4f}")
    return "\n".join(lines) + "\n"


def write_generic(ts, chans: dict) -> str:
    names = list(chans)
    head = ["t [s]"] + [f"{n}_a{ax} [g]" for n in names for ax in "xyz"]
    lines = [",".join(head)]
    G = {n: chans[n][1] / G0 for n in names}
    for k in range(ts.size):
        vals = [f"{ts[k]:.5f}"] + [f"{G[n][k, j]:.5f}" for n in names for j in range(3)]
        lines.append(",".join(vals))
    return "\n".join(lines) + "\n"


EXT = {"phyphox": "csv", "phyphox-zip": "zip", "sensorlog": "csv", "sensor-logger": "csv",
       "physics-toolbox": "csv", "generic": "csv"}
APP = {"phyphox": "phyphox (Acceleration with g, CSV export)",
       "phyphox-zip": "phyphox (Acceleration with g, zipped export)",
       "sensorlog": "SensorLog (iOS)", "sensor-logger": "Sensor Logger (TotalAcceleration.csv)",
       "physics-toolbox": "Physics Toolbox Sensor Suite (g-Force Meter)",
       "generic": "generic CSV (t [s], <channel>_ax [g], ...)"}


def _rounded(obj):
    if isinstance(obj, float):
        return float(f"{obj:.6g}")
    if isinstance(obj, dict):
        return {k: _rounded(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_rounded(v) for v in obj]
    return obj


def sidecar(sc: Scenario, info: dict, file_name: str, peaks: dict | None = None) -> dict:
    veh = sc.vehicle
    ks, cb, cr = veh.rates()
    sensors = {s.name: {"kind": s.kind, "description": s.description,
                        "forward_axis": forward_axis(s, sc.fmt != "generic"),
                        "mount_yaw_deg": s.yaw_deg, "mount_pitch_deg": s.pitch_deg,
                        "mount_roll_deg": s.roll_deg} for s in sc.sensors}
    d = {
        "source": "synthetic",
        "generator": GENERATOR, "generator_version": VERSION, "seed": sc.seed,
        "file": file_name, "app": APP[sc.fmt], "format": sc.fmt,
        "paper": sc.paper, "scenario": sc.scenario,
        "placement": sc.sensors[0].description if len(sc.sensors) == 1 else
        "see placements",
        "forward_axis": forward_axis(sc.sensors[0], sc.fmt != "generic"),
        "orientation": sensors[sc.sensors[0].name] if len(sc.sensors) == 1 else
        "see sensors",
        "vehicle": {"name": veh.name, "mass_kg": veh.mass, "wheelbase_m": veh.wheelbase,
                    "front_axle_load_share": veh.front_share,
                    "suspension_rate_N_per_m": [float(k) for k in ks],
                    "damper_bump_Ns_per_m": [float(c) for c in cb],
                    "damper_rebound_Ns_per_m": [float(c) for c in cr],
                    "tyre_stiffness_N_per_m": veh.k_tyre, "contact_patch_m": veh.patch,
                    "jounce_clearance_m": veh.jounce_clearance, "sources": veh.source},
        "speed_kmh": sc.speed_kmh,
        "bump": dict(sc.bump, tracks="both wheel tracks" if sc.tracks == "both"
                     else "left wheels only"),
        "road": {"iso8608_class": sc.road_class, "seeds": info["road_seeds"]},
        "sample_rate_hz": sc.fs, "duration_s": sc.duration,
        "gravity_included": True,
        "units": "as written by the app (see format)",
        "simulation": {k: v for k, v in info.items() if k != "road_seeds"},
        "published_comparison": published_comparison(sc.paper, sc.speed_kmh, peaks or {},
                                                     sc.stem),
        "licence": LICENCE,
        "notes": "SYNTHETIC: generated by a nonlinear virtual test drive, not measured. "
                 + sc.notes,
    }
    if sc.fmt == "sensor-logger":   # a single CSV carries no Metadata.csv: say the platform
        d["platform"] = "Android"
    if len(sc.sensors) > 1:
        d["channels"] = [s.name for s in sc.sensors]
        d["placements"] = {s.name: s.description for s in sc.sensors}
        d["sensors"] = sensors
    return _rounded(d)


def render(result) -> dict[str, bytes]:
    """File name -> bytes for one simulated scenario (data file and sidecar)."""
    sc = result["scenario"]
    ch = result["channels"]
    ts, a = ch[sc.sensors[0].name]
    name = f"{sc.stem}.synthetic.{EXT[sc.fmt]}"
    if sc.fmt == "phyphox":
        data = write_phyphox(ts, a).encode()
    elif sc.fmt == "phyphox-zip":
        data = write_phyphox_zip(ts, a, sc.duration)
    elif sc.fmt == "sensorlog":
        data = write_sensorlog(ts, a, *result["speed"]).encode()
    elif sc.fmt == "sensor-logger":
        data = write_sensor_logger(ts, a).encode()
    elif sc.fmt == "physics-toolbox":
        data = write_physics_toolbox(ts, a).encode()
    else:
        data = write_generic(ts, ch).encode()
    meta = sidecar(sc, result["info"], name, result.get("peaks"))
    js = (json.dumps(meta, indent=2, ensure_ascii=False) + "\n").encode()
    return {name: data, f"{sc.stem}.json": js}



__all__ = ["APP", "EXT", "GENERATOR", "LICENCE", "VERSION", "render", "sidecar", "write_generic",
           "write_phyphox", "write_phyphox_zip", "write_physics_toolbox", "write_sensor_logger",
           "write_sensorlog"]
