"""Caches: provenance of the committed results, and caches that prove
their contents (tampered, reordered, truncated or half-written pairs are
recomputed or refused, never reused)."""

import json

import numpy as np
import pandas as pd
import pytest

from railcorr import cache, growth, params, passage, reproduce

COMMITTED = sorted(cache.RESULTS_DIR.glob("*.json"))


def test_there_are_committed_caches():
    assert len(COMMITTED) >= 10, cache.RESULTS_DIR


@pytest.mark.parametrize("side", COMMITTED, ids=lambda p: p.stem)
def test_committed_hash_is_the_hash_of_its_own_record(side):
    meta = json.loads(side.read_text())
    assert meta["hash"] == cache.parameter_hash(meta["parameters"])


def _refuse(*args, **kwargs):
    raise AssertionError("a committed cache was recomputed: its parameter "
                         "record differs from today's code")


def test_committed_year_runs_are_todays_records(monkeypatch):
    """reproduce's full-mode year runs reuse the committed caches: the
    records today's code builds hash to the committed ones."""
    monkeypatch.setattr(growth, "run_jobs", _refuse)
    num = passage.Numerics(evaluated_bays=20)
    for name, traffic in (("year_passenger", params.PASSENGER_TRAFFIC),
                          ("year_freight", params.FREIGHT_TRAFFIC)):
        _, _, meta, reused = growth.cached_grow(
            name, params.SILENT_TRACK, traffic, n_realisations=7,
            numerics=num, executor="process")
        assert reused, name


def test_committed_wear_spectra_are_todays_record(monkeypatch, tmp_path):
    monkeypatch.setattr(passage, "simulate", _refuse)
    table = reproduce._wear_spectra(False, tmp_path)
    assert list(table.columns) == ["passenger 130", "passenger 80",
                                   "freight 80", "freight 130"]
