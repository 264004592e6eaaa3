"""The dynamic thermal state of run-ups (`run_up(..., thermal="dynamic")`, the lumped thermal
ODE; docs/thermal.md, "Run-ups"): checks against the static thermal equilibrium, the
closed-form exponential of the linearised film balance, the conservation of energy (by an
independent numpy evaluation of the heat flows) and the quasi-static limit."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.integrate import simpson

from _rhs_fd import rhs_differences

import turbodyn as td
from turbodyn.errors import AnalysisInputError
from turbodyn.transient.runup import equilibrium_state, run_up

RTOL = 1e-6


@pytest.fixture(scope="module")
def seed_thermal():
    return td.load_model("seed_thermal")


def _system(model, speed):
    """A dynamic-thermal system of `model` and its equilibrium state at `speed` [rad/s]."""
    r = run_up(model, speed, duration_s=1e-5, unbalance_offset_m=0.0, thermal="dynamic")
    return r.system, equilibrium_state(r.system, speed)


def _film_rate(dyn, system, y, speed, k):
    """Net heat into film k [W] (numpy twin of the compiled balance)."""
    f = dyn.heat_flows(system, y[None, :], np.array([speed]))
    return (f["generated_w"] - f["carried_w"] - f["to_inner_w"] - f["to_outer_w"])[0, k]


def _ramp_system(model):
    """A dynamic-thermal system on a ramp 80 -> 140 krpm in 10 ms, and a state off the
    equilibrium at 110 krpm (velocities, films 3 K below, rings 2 K above their equilibrium)."""
    from turbodyn.transient.profile import LinearProfile
    from turbodyn.transient.system import build_system
    from turbodyn.transient.thermal import DynamicThermal
    prof = LinearProfile(td.rpm(80e3), td.rpm(140e3), 0.01)
    tk, wk, pk = prof.arrays(0.01)
    s = build_system(model, n_knots=tk.size, thermal_ode=DynamicThermal.of(model))
    s.set_profile(tk, wk, pk)
    w = td.rpm(110e3)
    y = equilibrium_state(s, w)
    y[s.sl_v] = 1e-3
    nf = s.films.n_films
    y[s.temperature_slice.start:s.temperature_slice.start + nf] -= 3.0
    y[s.temperature_slice.start + nf:] += 2.0
    return s, y, 0.005, w


def test_compiled_temperature_rates_match_the_numpy_heat_flows(seed_thermal):
    """The compiled right-hand side's temperature rows against the numpy twin
    (`DynamicThermal.heat_flows`, film forces from `film_model_forces_reference`): films
    C_f dT_f/dt = generated - carried - conducted, rings C_r dT_r/dt = conducted from their
    films; and its mechanical rows are those of the isothermal kernel at the films' hot
    properties."""
    from turbodyn.transient.system import rotor_rhs
    from turbodyn.transient._thermal_ode_kernels import dynamic_films, rotor_rhs_dynamic
    s, y, t, w = _ramp_system(seed_thermal)
    dyn = s.thermal_ode
    out = np.empty(s.n_state)
    rotor_rhs_dynamic(t, y, s.pf, s.pi, 0, out)
    f = dyn.heat_flows(s, y[None, :], np.array([w]))
    net = (f["generated_w"] - f["carried_w"] - f["to_inner_w"] - f["to_outer_w"])[0]
    nf = dyn.net.nf
    rate = out[s.temperature_slice]
    assert rate[:nf] * dyn.film_capacity_j_k == pytest.approx(net, rel=1e-9, abs=1e-9)
    ring = np.zeros(dyn.net.nr)
    for k in range(nf):
        if dyn.net.node_in[k] >= 0:
            ring[dyn.net.node_in[k]] += f["to_inner_w"][0, k]
        if dyn.net.node_out[k] >= 0:
            ring[dyn.net.node_out[k]] += f["to_outer_w"][0, k]
    assert rate[nf:] * dyn.ring_capacity_j_k == pytest.approx(ring, rel=1e-9)
    assert np.all(np.abs(net) > 1.0)          # W: off the equilibrium, a real test
    mech = np.empty(s.n_state)
    dynamic_films(s.pf, s.pi, y)
    rotor_rhs(t, y, s.pf, s.pi, 0, mech)
    n_mech = s.temperature_slice.start
    assert np.array_equal(mech[:n_mech], out[:n_mech])
    c, mu = dyn.properties(y[s.temperature_slice][None, :])
    from turbodyn.bearings.thermal import film_properties
    c_ref, mu_ref = film_properties(dyn.net, y[s.temperature_slice], None)
    assert c[0] == pytest.approx(c_ref, rel=1e-12)
    assert mu[0] == pytest.approx(mu_ref, rel=1e-12)


def test_dynamic_jacobian_and_its_time_row_match_finite_differences(seed_thermal):
    """Every column (rotor, rings, ring speeds, temperatures) and the df/dt row of the
    dynamic Jacobian against central differences of the compiled right-hand side (steps: 1e-9 m,
    1e-4 m/s, 1 rad/s for ring speeds, 1e-2 K: truncation ~1e-8 of the rows' scale, the
    kernel's own differences ~1e-10), and the temperature rows' ring-speed columns entry by
    entry."""
    from turbodyn.transient._thermal_ode_kernels import rotor_jac_dynamic, rotor_rhs_dynamic
    s, y, t, w = _ramp_system(seed_thermal)
    n = s.n_state
    J = np.empty((n + 1, n))
    rotor_jac_dynamic(t, y, s.pf, s.pi, 0, J)
    Jfd = rhs_differences(rotor_rhs_dynamic, s, t, y, 2e-7, extra_step=1e-2)
    scale = np.abs(Jfd[:n]).max(axis=1, keepdims=True) + 1e-300
    assert (np.abs(J[:n] - Jfd[:n]) / scale).max() < 1e-5
    assert np.abs(J[n] - Jfd[n]).max() < 1e-5 * np.abs(Jfd[n]).max()
    # the coupling blocks are there: temperatures -> forces, film state -> heat
    t0 = s.temperature_slice.start
    # the films' heat against the ring speeds, entry by entry (tiny against their rows' scale
    # of the position columns): an inner film's carries its feed flow's centrifugal drop,
    # dQ/dw_r = -2 k w_r Q_feed / p_feed (the ring turns at ~25 krpm here: not clipped)
    nf = s.films.n_films
    cols = [s.spin_col(k) for k in range(len(s.spin_bearings))]
    ring_rows = J[t0:t0 + nf][:, cols]
    assert np.count_nonzero(ring_rows) == nf
    assert ring_rows == pytest.approx(Jfd[t0:t0 + nf][:, cols], rel=1e-6, abs=0)
    assert np.abs(J[:t0, t0:]).max() > 0 and np.abs(J[t0:, :t0]).max() > 0
    assert np.abs(J[n, t0:]).max() > 0


def test_constant_speed_from_the_thermal_equilibrium_stays_there(seed_thermal):
    """Started at the static thermal equilibrium (films, rings, rotor, ring speeds) at a
    constant speed, the temperatures stay. Tolerance 1e-5 K: the static solve converges to
    max|G(T) - T| < 1e-6 K (its equilibrium differs from the ODE's by about that, times
    1 / (1 - dG/dT) ~ 1) and the integrator at rtol 1e-6 adds nothing at rest; a wrong term
    (a heat flow missing, a heat capacity or sign wrong) moves the films by kelvins within
    their ~1.5 ms time constant."""
    w = td.rpm(100e3)
    r = run_up(seed_thermal, w, duration_s=0.01, unbalance_offset_m=0.0, rtol=RTOL,
               sample_rate_hz=1e4, thermal="dynamic")
    assert r.status == "completed"
    ds = r.dataset
    assert "dynamic" in ds.attrs["thermal_state"]
    from turbodyn.bearings.equilibrium import static_equilibrium
    eq = static_equilibrium(seed_thermal, w)
    for b, name in enumerate(ds.bearing.values):
        st = eq.bearings[str(name)]
        for key, ref in (("inner_film_temperature_c", st.inner.temperature_c),
                         ("outer_film_temperature_c", st.outer.temperature_c),
                         ("ring_temperature_c", st.ring_temperature_c)):
            v = ds[key].values[:, b]
            assert ds[key].attrs["units"] == "C"
            assert v[0] == pytest.approx(ref, abs=1e-9)       # started there
            assert np.max(np.abs(v - ref)) < 1e-5, key
    t_in = ds.inner_film_temperature_c.values[0]
    assert np.all(t_in > seed_thermal.oil.supply_temperature_c + 5.0)  # a real thermal state


def test_films_relax_from_the_supply_temperature_with_the_linearised_time_constant(seed_thermal):
    """Films started at the supply temperature (rotor, rings and ring speeds at the thermal
    equilibrium) relax to the static equilibrium as T_eq - (T_eq - T_s) exp(-t / tau) with
    tau = C_f / (-d(net heat)/dT_f), the slope of the film's balance (numpy twin, by central
    differences) with the mechanics and the rings held. At 30 krpm the rise is 1..3.3 K, so the
    balance is close to linear over it (viscosity -2.4 %/K); what the closed form leaves out:
    the journal and ring positions follow the viscosity (Q_side ~ eps) and the ring speed
    starts to follow the torques, each of order (relative viscosity change) x (their share of
    the balance): a few per cent of the rise, 1.5 % measured. Tolerance 4 % of the initial
    deviation over 12 ms (4.6..8 time constants); a heat capacity off by 20 % would give 7 %."""
    w = td.rpm(30e3)
    system, yeq = _system(seed_thermal, w)
    dyn = system.thermal_ode
    t0 = system.temperature_slice.start
    nf = dyn.net.nf
    lam = np.empty(nf)
    for k in range(nf):
        yp, ym = yeq.copy(), yeq.copy()
        yp[t0 + k] += 0.01
        ym[t0 + k] -= 0.01
        slope = (_film_rate(dyn, system, yp, w, k) - _film_rate(dyn, system, ym, w, k)) / 0.02
        lam[k] = -slope / dyn.film_capacity_j_k[k]
    assert np.all((1e3 / lam > 0.5) & (1e3 / lam < 3.0))  # ms (docs/thermal.md: 1.5..2 ms)
    y1 = yeq.copy()
    y1[t0:t0 + nf] = dyn.net.t_supply
    r = run_up(seed_thermal, w, duration_s=0.012, unbalance_offset_m=0.0, rtol=RTOL,
               sample_rate_hz=2e4, thermal="dynamic", initial_state=y1, store_state=True)
    assert r.status == "completed"
    t = r.dataset.time.values
    T = r.dataset.state.values[:, system.temperature_slice]
    for k in range(nf):
        rise = yeq[t0 + k] - dyn.net.t_supply
        assert rise > 0.05
        closed = yeq[t0 + k] - rise * np.exp(-lam[k] * t)
        assert np.max(np.abs(T[:, k] - closed)) < 0.04 * rise, k
        assert abs(T[-1, k] - yeq[t0 + k]) < 0.04 * rise   # at the static equilibrium


def test_energy_stored_equals_the_integral_of_the_heat_flows(seed_thermal):
    """From the supply temperature (films and rings) at 100 krpm for 6 ms: the heat stored,
    sum C_i (T_i(end) - T_i(0)), equals the integral of (generated - carried by the oil -
    conducted to shaft and housing), the heat flows recomputed from the stored states by the
    numpy film forces (`DynamicThermal.heat_flows`), Simpson's rule at 50 kHz (error
    ~(dt / tau)^4 ~ 1e-6 for tau ~ 1.2 ms; the states to rtol 1e-6). Tolerance 1e-4 of the
    heat stored (about 1.5e-5 of the heat generated)."""
    w = td.rpm(100e3)
    system, yeq = _system(seed_thermal, w)
    dyn = system.thermal_ode
    y1 = yeq.copy()
    y1[system.temperature_slice] = dyn.net.t_supply
    r = run_up(seed_thermal, w, duration_s=0.006, unbalance_offset_m=0.0, rtol=RTOL,
               sample_rate_hz=5e4, thermal="dynamic", initial_state=y1, store_state=True)
    assert r.status == "completed"
    ds = r.dataset
    t = ds.time.values
    Y = ds.state.values
    T = Y[:, system.temperature_slice]
    f = dyn.heat_flows(system, Y, 2 * np.pi * ds.speed_hz.values)
    net = f["generated_w"].sum(1) - f["carried_w"].sum(1)
    n = dyn.net
    for k in range(n.nf):  # conducted out of the network: to the shaft and the housing
        if n.node_in[k] < 0:
            net = net - f["to_inner_w"][:, k]
        if n.node_out[k] < 0:
            net = net - f["to_outer_w"][:, k]
    stored = float(np.sum(dyn.capacity_j_k * (T[-1] - T[0])))
    ring_stored = float(np.sum(dyn.ring_capacity_j_k * (T[-1, n.nf:] - T[0, n.nf:])))
    assert stored > 0.1 and ring_stored > 1e-3        # J: films and rings both heat up
    assert simpson(net, x=t) == pytest.approx(stored, rel=1e-4)


def test_slow_run_up_approaches_the_quasi_static_state(seed_thermal):
    """In a run-up slow against the thermal time constants the dynamic temperatures follow the
    quasi-static ones (the static thermal equilibrium of the current speed) with the lag of a
    first-order system on a ramp, tau dT_eq/dt: halving the ramp rate halves the lag, which
    tends to zero with the rate. To make 20..40 ms of simulated time "slow" the ring's heat
    capacity is cut 3000 times (its time constant from ~5 s to ~2 ms, like the films') and its
    polar inertia 100 times (its spin-up time from ~0.1 s to ~1 ms, so that the ring speed,
    which the static equilibrium assumes, does not lag either); longer runs of the seed grow
    its oil whirl (linearly unstable from 2 krpm) from round-off, which adds squeeze heating and
    is no part of this check. Measured lag ratios 0.52..0.59, 0.67 for the nearly concentric
    FRB1 inner film (its side flow ~ eps feels the beginning whirl); allowed 0.4..0.75; lag /
    heating rate 1.9..4.1 ms."""
    from turbodyn.bearings.equilibrium import equilibrium_sweep
    from turbodyn.transient.profile import LinearProfile
    th = dataclasses.replace(seed_thermal.thermal, ring_specific_heat_j_kg_k=380.0 / 3000.0)
    bearings = tuple(dataclasses.replace(b, ring_polar_inertia_kg_m2=b.ring_polar_inertia_kg_m2
                                         / 100.0) for b in seed_thermal.bearings)
    model = dataclasses.replace(seed_thermal, thermal=th, bearings=bearings)
    lags, taus = [], []
    for duration in (0.02, 0.04):
        prof = LinearProfile(td.rpm(15e3), td.rpm(25e3), duration)
        ds = run_up(model, prof, duration_s=duration, unbalance_offset_m=0.0, rtol=1e-5,
                    sample_rate_hz=1e3, thermal="dynamic").dataset
        assert ds.attrs["status"] == "completed"
        keep = ds.time.values >= 0.5 * duration  # past the start-up transient (> 3 tau)
        sw = equilibrium_sweep(model, 2 * np.pi * ds.speed_hz.values[keep])
        t_qs = np.concatenate([sw.temperature_c[:, :, 0], sw.temperature_c[:, :, 1],
                               sw.ring_temperature_c], 1)
        t_dyn = np.concatenate([ds[k].values[keep] for k in (
            "inner_film_temperature_c", "outer_film_temperature_c", "ring_temperature_c")], 1)
        lag = (t_qs - t_dyn).mean(0)
        rate = np.gradient(t_qs, ds.time.values[keep], axis=0).mean(0)
        assert np.all(rate > 0)       # every film and ring heats up on the way
        assert np.all(lag > 0)        # and the dynamic state lags behind
        lags.append(lag)
        taus.append(lag / rate)
    assert np.all((lags[1] / lags[0] > 0.4) & (lags[1] / lags[0] < 0.75))
    # the lag per heating rate is a time constant: the films' 1.5..3 ms (docs/thermal.md)
    assert np.all((taus[0] > 0.5e-3) & (taus[0] < 6e-3))


def test_bad_thermal_options_are_clear_errors(seed_thermal):
    w = td.rpm(50e3)
    with pytest.raises(AnalysisInputError, match=r"thermal: must be one of 'quasi_static', "
                       r"'dynamic', 'frozen' or None .*got 'hot'"):
        run_up(seed_thermal, w, duration_s=1e-4, thermal="hot")
    with pytest.raises(AnalysisInputError, match=r"thermal_speed_rad_s: only with "
                       r"thermal='frozen'.*thermal='dynamic'"):
        run_up(seed_thermal, w, duration_s=1e-4, thermal="dynamic", thermal_speed_rad_s=w)
    with pytest.raises(AnalysisInputError, match=r"thermal='frozen': needs thermal_speed_rad_s"):
        run_up(seed_thermal, w, duration_s=1e-4, thermal="frozen")
    with pytest.raises(AnalysisInputError, match=r"thermal='dynamic': needs a model with "
                       r"thermal.model = \"lumped\" .*'isothermal'"):
        run_up(td.load_model("seed"), w, duration_s=1e-4, thermal="dynamic")
    sheared = dataclasses.replace(seed_thermal, oil=dataclasses.replace(seed_thermal.oil,
                                                                        shear_thinning=True))
    with pytest.raises(AnalysisInputError, match=r"oil.shear_thinning = true is not supported"):
        run_up(sheared, w, duration_s=1e-4, thermal="dynamic")
    with pytest.raises(AnalysisInputError, match=r"initial_state: expected shape"):
        run_up(seed_thermal, w, duration_s=1e-4, thermal="dynamic",
               initial_state=np.zeros(3))


@pytest.mark.parametrize("args, needle", [
    (["--thermal", "hot"], "argument --thermal: invalid choice: 'hot'"),
    (["--thermal", "frozen"], "--thermal frozen: needs --thermal-speed-rpm"),
    (["--thermal", "dynamic", "--thermal-speed-rpm", "50000"],
     "--thermal-speed-rpm: only with --thermal frozen"),
])
def test_cli_thermal_option_errors(tmp_path, capsys, args, needle):
    from turbodyn.cli.main import main
    try:
        code = main(["runup", "seed_thermal", "--from-rpm", "50000", "--to-rpm", "50000",
                     "--duration-s", "0.0001", "--out", str(tmp_path / "o"), "--no-figures",
                     "--no-report", *args])
    except SystemExit as exc:  # argparse's own usage errors
        code = exc.code
    out, err = capsys.readouterr()
    assert code != 0
    assert needle in err
    assert "Traceback" not in out + err


def test_ring_specific_heat_field_is_read_and_checked(tmp_path):
    from turbodyn.model.io import dump_model, load_model
    from turbodyn.errors import ModelError
    text = dump_model(td.load_model("seed_thermal")).replace(
        "[thermal]\n", "[thermal]\nring_specific_heat_j_kg_k = 420.0\n")
    f = tmp_path / "m.toml"
    f.write_text(text)
    m = load_model(f)
    assert m.thermal.ring_specific_heat_j_kg_k == 420.0
    f.write_text(dump_model(m))
    assert load_model(f).thermal.ring_specific_heat_j_kg_k == 420.0   # round trip
    f.write_text(text.replace("= 420.0", "= -1.0"))
    with pytest.raises(ModelError, match=r"thermal.ring_specific_heat_j_kg_k"):
        load_model(f)
