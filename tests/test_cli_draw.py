"""`turbodyn draw`: the to-scale rotor schematic as a file; bad --out / --dpi exit 2."""
from __future__ import annotations

import struct

import pytest

from turbodyn.cli.main import main


def _run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def _png_size(path):
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", head[16:24])


def test_draw_writes_a_png_of_the_requested_resolution(tmp_path, capsys):
    target = tmp_path / "figs" / "seed.png"  # the folder is created
    code, out, _ = _run(capsys, "draw", "seed", "--out", str(target), "--dpi", "100")
    assert code == 0 and str(target) in out
    w1, h1 = _png_size(target)
    assert 400 < w1 < 1200 and 200 < h1 < 900
    big = tmp_path / "seed200.png"
    assert _run(capsys, "draw", "seed", "--out", str(big), "--dpi", "200")[0] == 0
    w2, h2 = _png_size(big)
    assert w2 == pytest.approx(2 * w1, abs=4) and h2 == pytest.approx(2 * h1, abs=4)


def test_draw_svg_names_the_components_and_numbers_the_nodes(tmp_path, capsys):
    target = tmp_path / "seed.svg"
    assert _run(capsys, "draw", "seed", "--out", str(target))[0] == 0
    svg = target.read_text()
    for text in ("compressor", "turbine", "FRB1", "FRB2", "floating ring", "Axial position z"):
        assert text in svg, text


@pytest.mark.parametrize("name,needle", [
    ("seed.jpg", "--out: the file name must end in .png, .svg, .pdf"),
    ("", "--out: the file name must end in"),
])
def test_draw_refuses_unknown_formats(tmp_path, capsys, name, needle):
    code, _, err = _run(capsys, "draw", "seed", "--out", str(tmp_path / name) if name else "")
    assert code == 2 and needle in err and "Traceback" not in err


def test_draw_refuses_a_folder_and_a_path_below_a_file(tmp_path, capsys):
    folder = tmp_path / "x.png"
    folder.mkdir()
    code, _, err = _run(capsys, "draw", "seed", "--out", str(folder))
    assert code == 2 and "is a folder" in err
    blocker = tmp_path / "file"
    blocker.write_text("")
    code, _, err = _run(capsys, "draw", "seed", "--out", str(blocker / "seed.png"))
    assert code == 2 and str(blocker) in err


def test_draw_refuses_a_bad_dpi(tmp_path, capsys):
    code, _, err = _run(capsys, "draw", "seed", "--out", str(tmp_path / "a.png"), "--dpi", "0")
    assert code == 2 and "--dpi: must lie in (0, 1200] (got 0)" in err
