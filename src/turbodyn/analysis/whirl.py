"""Orbit ellipses and whirl direction of harmonic node motions.

A node moving as x(t) = Re(X e^{i w t}), y(t) = Re(Y e^{i w t}) with w > 0 (a mode with
eigenvalue s + i w, or a synchronous response with w = Omega) traces an ellipse. Writing the
position as a complex number r = x + i y,

    r(t) = F e^{i w t} + B e^{-i w t},   F = (X + i Y) / 2,   B = (conj(X) + i conj(Y)) / 2,

splits the orbit into a forward (counter-clockwise seen from +z, the sense of the rotor spin)
and a backward circle. Then

    semi-major = |F| + |B|,   semi-minor = ||F| - |B||,
    inclination of the major axis = (arg F + arg B) / 2   (wrapped to (-pi/2, pi/2]),

and the node whirls forward when |F| > |B|, backward when |F| < |B|. A straight-line orbit
(|F| = |B|) has no rotation sense; it is labelled by the larger radius (forward on a tie) and
is ignored when the whirl of a whole mode is decided if any node has a clear sense.
"""
from __future__ import annotations

import numpy as np

FORWARD, BACKWARD, MIXED = "forward", "backward", "mixed"

#: nodes whose semi-major axis is below this fraction of the largest one are ignored
NEGLIGIBLE_AMPLITUDE = 1e-2
#: orbits with (|F| - |B|) / (|F| + |B|) below this are straight lines (no rotation sense)
LINE_ORBIT = 1e-6


def orbit_ellipse(x: np.ndarray, y: np.ndarray):
    """Ellipse of the orbits with complex amplitudes `x`, `y` (any equal shapes).

    Returns
    -------
    semi_major, semi_minor, inclination_rad, forward_radius, backward_radius : numpy.ndarray
        Same shape as `x`. The inclination is the angle of the major axis from +x towards +y,
        in (-pi/2, pi/2].
    """
    x = np.asarray(x, dtype=complex)
    y = np.asarray(y, dtype=complex)
    f = 0.5 * (x + 1j * y)
    b = 0.5 * (np.conj(x) + 1j * np.conj(y))
    rf, rb = np.abs(f), np.abs(b)
    incl = 0.5 * (np.angle(f) + np.angle(b))
    incl = np.where(incl > 0.5 * np.pi, incl - np.pi, incl)
    incl = np.where(incl <= -0.5 * np.pi, incl + np.pi, incl)
    return rf + rb, np.abs(rf - rb), incl, rf, rb


def whirl_sense(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """+1 where the orbit whirls forward (|F| >= |B|), -1 where backward. Integer array."""
    _, _, _, rf, rb = orbit_ellipse(x, y)
    return np.where(rf >= rb, 1, -1).astype(np.int8)


def sense_to_label(sense: np.ndarray) -> np.ndarray:
    """Integer senses (+1, -1, 0) -> labels ('forward', 'backward', 'mixed')."""
    sense = np.asarray(sense)
    out = np.full(sense.shape, MIXED, dtype=object)
    out[sense > 0] = FORWARD
    out[sense < 0] = BACKWARD
    return out.astype(str)


def mode_whirl_sense(x: np.ndarray, y: np.ndarray, *,
                     negligible: float = NEGLIGIBLE_AMPLITUDE) -> np.ndarray:
    """Whirl sense of whole modes from the orbits of their nodes (the last axis).

    A node counts when its semi-major axis is at least `negligible` times the largest one of the
    mode and its orbit is not a straight line; when no node of a mode has a clear sense, the
    straight-line nodes decide by their larger radius. Returns +1 (all counted nodes forward),
    -1 (all backward) or 0 (mixed), with the shape of `x` minus its last axis.
    """
    smaj, _, _, rf, rb = orbit_ellipse(x, y)
    big = smaj >= negligible * np.max(smaj, axis=-1, keepdims=True)
    ellip = (rf - rb) / np.where(smaj > 0, smaj, 1.0)
    clear = big & (np.abs(ellip) > LINE_ORBIT)
    use = np.where(np.any(clear, axis=-1, keepdims=True), clear, big)
    fwd = np.any(use & (rf >= rb), axis=-1)
    bwd = np.any(use & (rf < rb), axis=-1)
    return np.where(fwd & ~bwd, 1, np.where(bwd & ~fwd, -1, 0)).astype(np.int8)


def mode_whirl(x: np.ndarray, y: np.ndarray, **kw) -> np.ndarray:
    """Labels 'forward' | 'backward' | 'mixed' of `mode_whirl_sense`."""
    return sense_to_label(mode_whirl_sense(x, y, **kw))
