"""Import hygiene: `import turbodyn` stays light; the analysis package re-exports lazily."""
from __future__ import annotations

import subprocess
import sys

HEAVY = ("numba", "xarray", "scipy", "matplotlib")


def _loaded_after(statement: str) -> set[str]:
    code = (f"import sys; {statement}; "
            f"print(' '.join(m for m in {HEAVY!r} if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return set(out.stdout.split())


def test_import_turbodyn_does_not_import_numba_xarray_scipy_or_matplotlib():
    assert _loaded_after("import turbodyn") == set()


def test_analysis_package_reexports_lazily():
    assert _loaded_after("import turbodyn.analysis") == set()
    assert "xarray" in _loaded_after("from turbodyn.analysis import modes")
    from turbodyn import analysis
    from turbodyn.analysis.modal import modes
    from turbodyn.analysis.unbalance import unbalance_response
    assert analysis.modes is modes and analysis.unbalance_response is unbalance_response
    assert set(analysis.__all__) <= set(dir(analysis))
