"""The reference tables ship inside the package; caches go where a
non-editable install can write them.

Manual check of a non-editable install (not run here: it builds a wheel)::

    python -m venv "$VENV" --system-site-packages  # its python: $VENV_PYTHON
    "$VENV_PYTHON" -m pip install --no-deps .
    cd "$HOME" && env -u PYTHONPATH "$VENV_PYTHON" -c \\
        "import railcorr, railcorr.roughness as r; print(railcorr.__file__, \\
         railcorr.paper_targets().shape, r.iso3095_limit().shape)"
"""

import tomllib
from pathlib import Path

import pytest

import railcorr
from railcorr import cache, data
from railcorr import roughness as rough

ROOT = Path(__file__).resolve().parents[1]


def test_reference_tables_are_package_data():
    conf = tomllib.loads((ROOT / "pyproject.toml").read_text())
    patterns = conf["tool"]["setuptools"]["package-data"]["railcorr"]
    assert "tables/*.csv" in patterns
    for name in data.REFERENCE_TABLES:
        assert (ROOT / "railcorr" / "tables" / name).is_file(), name
        assert not (ROOT / "data" / name).exists(), f"{name} left in data/"


def test_reference_tables_load_through_importlib_resources(monkeypatch):
    # without a working copy's data/ they still load (the package's own)
    monkeypatch.setattr(data, "DATA_DIR", ROOT / "no-such-folder" / "data")
    assert railcorr.paper_targets().loc["pinned_pinned_hz", "unit"] == "Hz"
    assert rough.iso3095_limit().index.name == "wavelength_m"
    assert set(rough.cnossos_contact_filter().columns) == {50e3, 100e3}
    with pytest.raises(ValueError, match="not a railcorr reference table"):
        data.read_reference_csv("example_mobility_synthetic.csv")


def test_results_go_to_the_working_copy_the_env_or_the_user_cache(
        monkeypatch, tmp_path):
    monkeypatch.delenv("RAILCORR_RESULTS", raising=False)
    assert cache.results_dir() == ROOT / "data" / "results"
    monkeypatch.setenv("RAILCORR_RESULTS", str(tmp_path / "mine"))
    assert cache.results_dir() == tmp_path / "mine"
    monkeypatch.delenv("RAILCORR_RESULTS")
    monkeypatch.setattr(cache, "SOURCE_DATA_DIR", None)   # installed
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache.results_dir() == tmp_path / "xdg" / "railcorr" / "results"
    monkeypatch.delenv("XDG_CACHE_HOME")
    assert cache.results_dir() == (Path.home() / ".cache" / "railcorr"
                                   / "results")
