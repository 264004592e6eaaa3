"""Synthetic datasets to the schemas of docs/datasets.md, for the plotting tests.

They mimic the analyses' output (closed forms, no FE): a rigid-disk Jeffcott rotor with
gyroscopic splitting for the Campbell diagram, a 5-node rotor for mode shapes, a single-degree
unbalance response for the Bode plot, and run-up / equilibrium curves of plausible shape.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

RPM = 60.0 / (2.0 * np.pi)


def campbell_dataset(n_speed: int = 121, max_rpm: float = 150e3) -> xr.Dataset:
    """Four modes: cylindrical pair (forward goes unstable), conical pair split by Ip/Id."""
    rpm = np.linspace(0.0, max_rpm, n_speed)
    w = rpm / RPM  # rad/s
    a = 1.4  # Ip / Id
    w0c = 2 * np.pi * 320.0
    disc = np.sqrt((a * w) ** 2 + 4 * w0c ** 2)
    fb_con = (-a * w + disc) / 2 / (2 * np.pi)
    ff_con = (a * w + disc) / 2 / (2 * np.pi)
    f_cyl = 110.0 + 0.0004 * rpm
    freq = np.stack([f_cyl - 6.0, f_cyl + 6.0 * (1 + rpm / max_rpm), fb_con, ff_con], axis=1)
    ld = np.stack([0.8 - 0.3 * rpm / max_rpm, 0.6 - 0.9 * rpm / max_rpm,
                   1.2 + 0 * rpm, 0.9 - 0.5 * rpm / max_rpm], axis=1)
    whirl = np.empty(freq.shape, dtype=object)
    whirl[:, 0] = "backward"
    whirl[:, 1] = "forward"
    whirl[:, 2] = "backward"
    whirl[:, 3] = "forward"
    whirl[rpm < 12e3, 0] = "mixed"
    whirl[rpm < 12e3, 1] = "mixed"
    speed_hz = rpm / 60.0
    crit_s, crit_f, harm, crit_m, crit_w = [], [], [], [], []
    for n in (1.0,):
        for m in range(4):
            d = freq[:, m] - n * speed_hz
            idx = np.flatnonzero(np.sign(d[:-1]) != np.sign(d[1:]))
            for i in idx:
                t = d[i] / (d[i] - d[i + 1])
                s = rpm[i] + t * (rpm[i + 1] - rpm[i])
                crit_s.append(s)
                crit_f.append(n * s / 60.0)
                harm.append(n)
                crit_m.append(m + 1)
                crit_w.append(whirl[i, m])
    onset = float(np.interp(0.0, -ld[:, 1], rpm))
    ds = xr.Dataset(
        {
            "frequency_hz": (("speed", "mode"), freq, {"units": "Hz"}),
            "log_decrement": (("speed", "mode"), ld, {"units": "1"}),
            "damping_ratio": (("speed", "mode"), ld / np.sqrt(4 * np.pi ** 2 + ld ** 2)),
            "whirl": (("speed", "mode"), whirl.astype(str)),
            "stable": (("speed", "mode"), ld > 0),
            "critical_speeds_rpm": (("critical",), np.asarray(crit_s), {"units": "rpm"}),
            "critical_frequency_hz": (("critical",), np.asarray(crit_f), {"units": "Hz"}),
            "harmonic": (("critical",), np.asarray(harm)),
            "critical_mode": (("critical",), np.asarray(crit_m)),
            "critical_whirl": (("critical",), np.asarray(crit_w, dtype=str)),
        },
        coords={"speed": ("speed", w, {"units": "rad/s"}),
                "speed_rpm": ("speed", rpm, {"units": "rpm"}),
                "mode": np.arange(1, 5)},
        attrs={"instability_onset_rpm": onset, "model": "synthetic Jeffcott"},
    )
    return ds


def modes_dataset(n_node: int = 5, length_m: float = 0.105, n_mode: int = 4) -> xr.Dataset:
    """Bending-like shapes with elliptical, partly backward orbits (node_whirl mixed)."""
    z = np.linspace(0.0, length_m, n_node)
    s = z / length_m
    shapes = np.zeros((n_mode, n_node, 2), complex)
    whirl, node_whirl = [], np.empty((n_mode, n_node), dtype=object)
    for m in range(n_mode):
        amp = np.cos(np.pi * (m % 2 + 0.0) * s) if m < 2 else np.cos(np.pi * (m - 1) * s)
        amp = amp + 0.3 * (m == 0)
        ecc = 0.6 if m % 2 == 0 else 0.3
        sense = -1j if m != 1 else 1j  # forward: y lags x by 90 deg (CCW)
        shapes[m, :, 0] = amp
        shapes[m, :, 1] = sense * ecc * amp * (1.0 - 0.8 * (m == 3) * s)
        if m == 3:  # a mixed mode: the far end whirls backward
            shapes[m, n_node // 2 + 1:, 1] *= -1
        cross = np.imag(np.conj(shapes[m, :, 0]) * shapes[m, :, 1])
        node_whirl[m] = np.where(cross < 0, "forward", "backward")  # Im(conj X Y) < 0: CCW
        fw = np.all(cross < 0)
        bw = np.all(cross > 0)
        whirl.append("forward" if fw else "backward" if bw else "mixed")
    t = np.linspace(0, 2 * np.pi, 361)
    orb_x = np.real(shapes[..., 0, None] * np.exp(1j * t))
    orb_y = np.real(shapes[..., 1, None] * np.exp(1j * t))
    r = np.hypot(orb_x, orb_y)
    ds = xr.Dataset(
        {
            "frequency_hz": (("mode",), np.array([95.0, 130.0, 410.0, 1020.0][:n_mode])),
            "log_decrement": (("mode",), np.array([0.45, -0.05, 1.1, 0.3][:n_mode])),
            "damping_ratio": (("mode",), np.array([0.07, -0.008, 0.17, 0.05][:n_mode])),
            "stable": (("mode",), np.array([True, False, True, True][:n_mode])),
            "whirl": (("mode",), np.asarray(whirl)),
            "shape": (("mode", "node", "direction"), shapes),
            "semi_major": (("mode", "node"), r.max(-1)),
            "semi_minor": (("mode", "node"), r.min(-1)),
            "inclination_rad": (("mode", "node"), np.zeros((n_mode, n_node))),
            "node_whirl": (("mode", "node"), node_whirl.astype(str)),
        },
        coords={"mode": np.arange(1, n_mode + 1), "node": np.arange(1, n_node + 1),
                "direction": ["x", "y"], "z_m": ("node", z, {"units": "m"})},
        attrs={"speed_rpm": 60000.0},
    )
    return ds


def unbalance_dataset(n_speed: int = 200, n_node: int = 3) -> xr.Dataset:
    """Two-mode, anisotropic unbalance response (closed-form SDOF sums)."""
    rpm = np.linspace(500.0, 12000.0, n_speed)
    w = rpm / RPM
    amp = np.zeros((n_speed, n_node, 2))
    ph = np.zeros((n_speed, n_node, 2))
    pairs = ((2 * np.pi * 60, 2 * np.pi * 150), (2 * np.pi * 70, 2 * np.pi * 160))
    for d, (w1, w2) in enumerate(pairs):
        for j in range(n_node):
            h = 0.0j
            for wn, zeta, phi in ((w1, 0.05, 1.0), (w2, 0.04, np.cos(np.pi * j / (n_node - 1)))):
                r = w / wn
                h = h + phi * 1e-5 * r ** 2 / (1 - r ** 2 + 2j * zeta * r)
            if d == 1:
                h = h * np.exp(-0.5j * np.pi)
            amp[:, j, d] = np.abs(h)
            ph[:, j, d] = np.degrees(np.angle(h))
    ax_ = amp[..., 0] * np.exp(1j * np.radians(ph[..., 0]))
    ay_ = amp[..., 1] * np.exp(1j * np.radians(ph[..., 1]))
    t = np.linspace(0, 2 * np.pi, 181)
    r = np.hypot(np.real(ax_[..., None] * np.exp(1j * t)), np.real(ay_[..., None] * np.exp(1j * t)))
    return xr.Dataset(
        {
            "amplitude_m": (("speed", "node", "direction"), amp, {"units": "m"}),
            "phase_deg": (("speed", "node", "direction"), ph, {"units": "deg"}),
            "semi_major_m": (("speed", "node"), r.max(-1), {"units": "m"}),
            "semi_minor_m": (("speed", "node"), r.min(-1), {"units": "m"}),
        },
        coords={"speed": w, "speed_rpm": ("speed", rpm), "node": np.arange(1, n_node + 1),
                "direction": ["x", "y"], "z_m": ("node", np.linspace(0, 1.5, n_node))},
    )


def equilibrium_dataset(n_speed: int = 60) -> xr.Dataset:
    rpm = np.linspace(10e3, 200e3, n_speed)
    w = rpm / RPM
    s = rpm / 200e3
    bearings = ["FRB1", "FRB2"]
    ie = np.stack([0.7 - 0.5 * s, 0.8 - 0.55 * s], axis=1)
    oe = np.stack([0.9 - 0.4 * s ** 0.5, 0.95 - 0.42 * s ** 0.5], axis=1)
    rsr = np.stack([0.38 - 0.12 * s, 0.36 - 0.13 * s], axis=1)
    pl = np.stack([300 * s ** 2 + 5, 320 * s ** 2 + 6], axis=1)
    return xr.Dataset(
        {
            "inner_eccentricity_ratio": (("speed", "bearing"), ie),
            "outer_eccentricity_ratio": (("speed", "bearing"), oe),
            "ring_speed_ratio": (("speed", "bearing"), rsr),
            "power_loss_w": (("speed", "bearing"), pl, {"units": "W"}),
        },
        coords={"speed": w, "speed_rpm": ("speed", rpm), "bearing": bearings},
    )


def runup_dataset(duration_s: float = 1.0, fs: float = 20000.0) -> xr.Dataset:
    """Run-up 80 -> 2000 Hz to docs/runup.md: 1X unbalance whirl plus a 0.4X film whirl that
    grows above ~700 Hz; rings at 0.3 x rotor speed."""
    t = np.arange(0.0, duration_s, 1.0 / fs)
    sp = 80.0 + 1920.0 * t / duration_s
    theta = 2 * np.pi * np.cumsum(sp) / fs
    bearings = ["FRB1", "FRB2"]
    grow = np.clip((sp - 700.0) / 500.0, 0.0, 1.0)
    ci, co = 34e-6, 74e-6
    jx = np.zeros((t.size, 2))
    jy = np.zeros((t.size, 2))
    rx = np.zeros((t.size, 2))
    ry = np.zeros((t.size, 2))
    for b in range(2):
        a1, a2 = 3e-6 * (1 + b), 16e-6 * grow * (1 - 0.3 * b)
        jx[:, b] = a1 * np.cos(theta) + a2 * np.cos(0.4 * theta)
        jy[:, b] = -6e-6 + a1 * np.sin(theta) + a2 * np.sin(0.4 * theta)
        rx[:, b] = 0.6 * a1 * np.cos(theta - 0.3) + 2.0 * a2 * np.cos(0.4 * theta - 0.2)
        ry[:, b] = -30e-6 + 0.6 * a1 * np.sin(theta - 0.3) + 2.0 * a2 * np.sin(0.4 * theta - 0.2)
    rho = np.stack([0.34 - 0.08 * sp / 2000.0, 0.32 - 0.09 * sp / 2000.0], axis=1)
    nodes = np.arange(1, 5)
    x = np.zeros((t.size, 4))
    y = np.zeros((t.size, 4))
    for i, w in enumerate((1.5, 1.0, 1.0, 1.3)):
        x[:, i] = w * (jx[:, i % 2] + rx[:, i % 2])
        y[:, i] = w * (jy[:, i % 2] + ry[:, i % 2])
    return xr.Dataset(
        {
            "x_m": (("time", "node"), x, {"units": "m"}),
            "y_m": (("time", "node"), y, {"units": "m"}),
            "ring_x_m": (("time", "bearing"), rx, {"units": "m"}),
            "ring_y_m": (("time", "bearing"), ry, {"units": "m"}),
            "journal_rel_x_m": (("time", "bearing"), jx, {"units": "m"}),
            "journal_rel_y_m": (("time", "bearing"), jy, {"units": "m"}),
            "ring_speed_ratio": (("time", "bearing"), rho, {"units": "1"}),
            "inner_eccentricity_ratio": (("time", "bearing"), np.hypot(jx, jy) / ci),
            "outer_eccentricity_ratio": (("time", "bearing"), np.hypot(rx, ry) / co),
        },
        coords={"time_s": ("time", t, {"units": "s"}),
                "speed_hz": ("time", sp, {"units": "Hz"}),
                "rotor_angle_rad": ("time", theta),
                "node": nodes, "node_z_m": ("node", np.array([0, 0.033, 0.072, 0.105])),
                "bearing": bearings, "bearing_node": ("bearing", [2, 3]),
                "bearing_type": ("bearing", ["floating_ring"] * 2)},
        attrs={"sample_rate_hz": fs, "status": "completed", "message": "ok"},
    ).set_xindex("time_s")


def waterfall_dataset(n_slice: int = 40, n_freq: int = 400, full: bool = False) -> xr.Dataset:
    """To the schema of turbodyn.post.waterfall: (slice, frequency_hz), speed_hz (slice)."""
    speed_hz = np.linspace(100.0, 2000.0, n_slice)
    f = np.linspace(-2500.0 if full else 0.0, 2500.0, n_freq)
    df = f[1] - f[0]
    amp = np.zeros((n_slice, n_freq))
    for i, s in enumerate(speed_hz):
        a1 = 3e-6 * (1 + 2 * np.exp(-((s - 900) / 150) ** 2))
        a2 = 15e-6 * np.clip((s - 700) / 500, 0, 1)
        amp[i] = (a1 * np.exp(-0.5 * ((f - s) / df) ** 2)
                  + a2 * np.exp(-0.5 * ((f - 0.42 * s) / df) ** 2) + 5e-9)
        if full:
            amp[i] += 0.3 * a1 * np.exp(-0.5 * ((f + s) / df) ** 2)
    rho = np.stack([0.34 - 0.08 * speed_hz / 2000.0, 0.32 - 0.09 * speed_hz / 2000.0], axis=1)
    return xr.Dataset(
        {"amplitude_m": (("slice", "frequency_hz"), amp, {"units": "m"}),
         "amplitude_1x_m": (("slice",), amp.max(axis=1), {"units": "m"}),
         "ring_speed_ratio": (("slice", "bearing"), rho)},
        coords={"slice": np.arange(n_slice), "frequency_hz": f,
                "speed_hz": ("slice", speed_hz), "time_s": ("slice", speed_hz / 2000.0),
                "bearing": ["FRB1", "FRB2"]},
        attrs={"where": "rotor node 1", "direction": "x", "resolution_hz": df,
               "spectrum": "full" if full else "onesided"},
    )


def tracks_dataset(wf: xr.Dataset) -> xr.Dataset:
    """A minimal subsynchronous_components result: per-slice whirl fractions per bearing."""
    rho = wf["ring_speed_ratio"].values
    return xr.Dataset(
        {"inner_whirl_fraction": (("slice", "bearing"), 0.5 * (1 + rho)),
         "outer_whirl_fraction": (("slice", "bearing"), 0.5 * rho),
         "dominant_frequency_hz": (("slice",), 0.42 * wf["speed_hz"].values)},
        coords={"slice": wf["slice"].values, "speed_hz": ("slice", wf["speed_hz"].values),
                "bearing": wf["bearing"].values})
