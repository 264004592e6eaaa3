"""Post-processing of run-ups: pure numpy / xarray, no plotting, no physics integration.

==================  ==========================================================================
module              responsibility
==================  ==========================================================================
spectra             amplitude-true windowed spectra, spectral peaks, DTFT peak refinement,
                    order tracking (1X against the rotor angle)
waterfall           waterfall Dataset (slice, frequency_hz); sub-synchronous peaks, tracks and
                    their labels (inner-/outer-film whirl); dominant sub-synchronous component
orbits              orbit extraction, orbit radius, largest film eccentricities
poincare            once-per-revolution sections, period detection, bifurcation diagrams
events              frequency jumps of the dominant whirl; Total Instability onset
==================  ==========================================================================

Inputs are run-up Datasets (docs/runup.md); outputs are xarray Datasets or plain dicts with
SI units in their names or ``units`` attributes. Methods and criteria: docs/postprocessing.md.
"""
from __future__ import annotations

from .events import detect_jumps, detect_total_instability
from .orbits import max_film_eccentricity, orbit, orbit_radius
from .poincare import bifurcation_diagram, poincare_period, poincare_section
from .spectra import (amplitude_spectrum, coherent_gain, refine_peak, spectral_peaks,
                      synchronous_component, window_values)
from .waterfall import dominant_subsynchronous, subsynchronous_components, waterfall

__all__ = [
    "amplitude_spectrum", "bifurcation_diagram", "coherent_gain", "detect_jumps",
    "detect_total_instability", "dominant_subsynchronous", "max_film_eccentricity", "orbit",
    "orbit_radius", "poincare_period", "poincare_section", "refine_peak", "spectral_peaks",
    "subsynchronous_components", "synchronous_component", "waterfall", "window_values",
]
