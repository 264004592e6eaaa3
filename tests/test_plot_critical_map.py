"""The critical speed map figure, on the real analysis of Friswell Example 5.9.1."""
import numpy as np

from turbodyn.analysis.critical_map import critical_speed_map
from turbodyn.model.io import load_model
from turbodyn.plot import plot_critical_map, save_figure


def test_critical_map_figure(tmp_path):
    ds = critical_speed_map(load_model("friswell_5_9_1"), np.logspace(5, 9, 9), n_modes=3)
    fig = plot_critical_map(ds)
    ax = fig.axes[0]
    assert "[N/m]" in ax.get_xlabel() and "[rpm]" in ax.get_ylabel()
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    # one forward and one backward line per mode, drawn from the dataset's values
    assert len(ax.get_lines()) == 2 * ds.sizes["mode"]
    np.testing.assert_allclose(ax.get_lines()[0].get_ydata(),
                               ds["forward_critical_speed_rpm"].isel(mode=0).values)
    assert ax.get_legend() is not None
    paths = save_figure(fig, tmp_path / "cmap")
    assert all(p.stat().st_size > 1000 for p in paths)
