"""Import hygiene: `import turbodyn` stays light; the analysis package re-exports lazily."""
from __future__ import annotations

import subprocess
import sys

HEAVY = ("numba", "xarray", "scipy", "matplotlib", "numpy")


def _loaded_after(statement: str) -> set[str]:
    code = (f"import sys; {statement}; "
            f"print(' '.join(m for m in {HEAVY!r} if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return set(out.stdout.split())


def test_import_turbodyn_does_not_import_numpy_numba_xarray_scipy_or_matplotlib():
    assert _loaded_after("import turbodyn") == set()


def test_analysis_package_reexports_lazily():
    assert _loaded_after("import turbodyn.analysis") == set()
    assert "xarray" in _loaded_after("from turbodyn.analysis import modes")
    from turbodyn import analysis
    from turbodyn.analysis.modal import modes
    from turbodyn.analysis.unbalance import unbalance_response
    assert analysis.modes is modes and analysis.unbalance_response is unbalance_response
    assert set(analysis.__all__) <= set(dir(analysis))


def test_cli_asks_for_one_blas_thread_before_numpy_unless_the_user_chose():
    code = ("import sys, os; import turbodyn.cli.main; "
            "print(os.environ['OPENBLAS_NUM_THREADS'], os.environ['OMP_NUM_THREADS'])")
    env = {k: v for k, v in __import__("os").environ.items()
           if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env=env)
    assert out.stdout.split() == ["1", "1"]
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env=env | {"OPENBLAS_NUM_THREADS": "2"})
    assert out.stdout.split() == ["2", "1"]
    # the variables only work if numpy was not loaded before them
    assert "numpy" not in _loaded_after("import turbodyn.cli.main")
