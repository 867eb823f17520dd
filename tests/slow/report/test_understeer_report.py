"""The understeer report end to end on the tests' bicycle plant (quick events), two set-ups.

- its numbers: on the linear plant (see tests/integration/events/test_constant_radius.py) both
  methods give the closed-form K_us (within 3 % and 5 %: the plant is a dynamic model,
  not the closed form; the closed form itself is reproduced exactly by the analysis in
  tests/unit/events/test_steady_state_analysis.py), and the CSV, JSON, HTML and PDF carry
  the same values;
- the HTML is self-contained: every image a data URI, no script, stylesheet, font or
  address from outside;
- the PDF has the text pages and one page per figure, and its text holds the K_us values
  of the HTML;
- the camber-free tyre of the budget's rerun has no camber force and is otherwise the car's.
"""

import csv
import json
import math
import re
import zlib
from html.parser import HTMLParser

import numpy as np
import pytest
from plant import PlantParameters
from plant_backend import PlantBackend
from support import REFERENCE_CAR

from fsae_mbs import load_vehicle
from fsae_mbs.report import document, understeer_report
from fsae_mbs.report.runs import run_setup, without_camber

LINEAR = dict(friction=15.0, stiffness_b_per_rad=3.0, rear_stiffness_factor=2.0)
STIFFER_FRONT = dict(friction=15.0, stiffness_b_per_rad=3.75, rear_stiffness_factor=1.6)


def linear_plant_k_us(road_friction, parameters) -> float:
    p = PlantParameters(**parameters)
    return (1.0 - 1.0 / p.rear_stiffness_factor) / (
        p.friction * road_friction * p.shape_c * p.stiffness_b_per_rad
    )


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    vehicle = load_vehicle(REFERENCE_CAR)
    softer = vehicle.with_setup(vehicle.setup.with_values({"front.arb_rocker_lever_m": 0.035}))
    runs = [
        run_setup(vehicle, "baseline", quick=True, backend=PlantBackend(**LINEAR)),
        run_setup(softer, "stiffer front tyres", quick=True, backend=PlantBackend(**STIFFER_FRONT)),
    ]
    folder = tmp_path_factory.mktemp("understeer")
    files = understeer_report.write(runs, folder, quick=True)
    return vehicle, runs, files


def test_both_methods_give_the_closed_form_k_us_of_the_linear_plant(report):
    vehicle, runs, _ = report
    for run, parameters in zip(runs, (LINEAR, STIFFER_FRONT), strict=True):
        expected = linear_plant_k_us(vehicle.road_friction, parameters)
        circle, step = run.numbers["constant_radius"], run.numbers["step_steer"]
        assert circle["k_us_rad_per_g"] == pytest.approx(expected, rel=0.03)
        # at constant speed K_us is the steer slope less l g / v^2, a difference of two
        # numbers about twelve times larger: 0.3 % on the slope is 4 % on K_us
        assert step["k_us_rad_per_g"] == pytest.approx(expected, rel=0.05)
        assert run.numbers["tau_s"] == pytest.approx(PlantParameters().steering_ratio, rel=0.01)
        assert run.numbers["constant_radius"]["lltd_front"] == pytest.approx(0.5, abs=1e-9)
        assert run.numbers["agreement"]["verdict"] in ("agree", "intervals overlap")
    # the plant has no roll, steer or slip-angle channels: no budget, said so
    assert runs[0].numbers["budget"] is None


def test_csv_and_json_hold_the_numbers(report):
    _, runs, files = report
    data = json.loads(files["json"].read_text())
    rows = {(row["quantity"], row["unit"]): row for row in csv.DictReader(files["csv"].open())}
    for run in runs:
        k_us = run.numbers["constant_radius"]["k_us_rad_per_g"]
        assert data["setups"][run.label]["constant_radius"]["k_us_rad_per_g"] == k_us
        assert float(rows[("K_us constant radius", "rad/g")][run.label]) == k_us


class _References(HTMLParser):
    """Every tag and every attribute that can load something."""

    def __init__(self):
        super().__init__()
        self.tags, self.sources = [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        self.sources += [value for name, value in attrs if name in ("src", "href", "srcset")]


def test_html_is_self_contained(report):
    _, runs, files = report
    text = files["html"].read_text()
    parser = _References()
    parser.feed(text)
    assert parser.sources and all(s.startswith("data:image/png;base64,") for s in parser.sources)
    assert not {"script", "link", "iframe", "object", "embed"} & set(parser.tags)
    assert not re.search(r"https?://|@import|url\(|@font-face", text)
    figures = understeer_report.build(runs, quick=True).figures
    assert parser.tags.count("img") == len(figures) >= 5
    assert text.count("<figcaption>") == len(figures)


def pdf_text(path) -> str:
    """The text drawn on a matplotlib PDF's pages (its Tj and TJ strings, in order)."""
    data = path.read_bytes()
    chunks = []
    for stream in re.findall(rb"stream\r?\n(.*?)\r?\nendstream", data, re.S):
        try:
            chunks.append(zlib.decompress(stream))
        except zlib.error:
            continue
    words = []
    for chunk in chunks:
        for array, single in re.findall(
            rb"\[(.*?)\]\s*TJ|\((.*?)\)\s*Tj", b"\n".join([chunk]), re.S
        ):
            pieces = re.findall(rb"\(((?:\\.|[^\\)])*)\)", array) if array else [single]
            words.append(b"".join(pieces).replace(b"\\(", b"(").replace(b"\\)", b")"))
    return b"\n".join(words).decode("latin-1")


def test_pdf_has_the_pages_and_the_k_us_of_the_html(report):
    _, runs, files = report
    built = understeer_report.build(runs, quick=True)
    data = files["pdf"].read_bytes()
    pages = len(re.findall(rb"/Type\s*/Page\b(?!s)", data))
    assert pages == len(document.text_pages(built)) + len(built.figures)
    html_text, text = files["html"].read_text(), pdf_text(files["pdf"])
    for run in runs:
        for method in ("constant_radius", "step_steer"):
            value = f"{run.numbers[method]['k_us_rad_per_g']:.4f}"
            assert value in html_text and value in text


def test_camber_free_tyre_has_no_camber_force_and_is_otherwise_the_cars():
    vehicle = load_vehicle(REFERENCE_CAR)
    free = without_camber(vehicle)
    fz, gamma = 800.0, math.radians(3.0)
    tyre, plain = free.tyre, vehicle.tyre
    cambered = tyre.evaluate(fz, alpha=0.0, gamma=gamma)
    upright = tyre.evaluate(fz, alpha=0.0, gamma=0.0)
    assert float(np.asarray(cambered.fy)) == pytest.approx(float(np.asarray(upright.fy)), abs=1e-9)
    assert abs(float(np.asarray(plain.evaluate(fz, alpha=0.0, gamma=gamma).fy))) > 10.0
    for alpha in (0.02, 0.08):
        assert float(np.asarray(tyre.evaluate(fz, alpha=alpha).fy)) == pytest.approx(
            float(np.asarray(plain.evaluate(fz, alpha=alpha).fy))
        )
