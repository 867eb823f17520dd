"""The study file is checked before any case runs; each error names the file and the key."""

from __future__ import annotations

import pytest
from support import REPO

from fsae_mbs.errors import InputError
from fsae_mbs.studies.study_file import load_study


def _refused(path, key: str, words: str = "") -> InputError:
    with pytest.raises(InputError) as caught:
        load_study(path)
    error = caught.value
    assert error.file == path, f"error names {error.file}, not the study file"
    assert error.key == key, f"error names key {error.key!r}, expected {key!r}"
    assert words in str(error)
    return error


def test_the_lap_study_loads_with_its_factors(write_study):
    study = load_study(write_study())
    assert [f.name for f in study.factors] == [
        "static_camber_deg",
        "front.arb_rocker_lever_m",
        "front.damper_clicks",
    ]
    camber, lever, clicks = study.factors
    assert camber.keys == ("front.static_camber_deg", "rear.static_camber_deg")
    assert lever.levels == pytest.approx((0.03, 0.05, 0.07))  # "0.03:0.07:3"
    assert not clicks.numeric and camber.numeric
    assert [o.name for o in study.objectives] == ["min:lap_time_s", "max:max_lat_acc_g"]


def test_a_wrong_top_level_key_is_refused(write_study):
    _refused(write_study(('name = "lap_study"', 'nmae = "lap_study"')), "nmae", "unknown key")


def test_a_wrong_key_in_a_factor_is_refused(write_study):
    path = write_study(('range = "0.03:0.07:3"', 'rnage = "0.03:0.07:3"'))
    _refused(path, "factors[1].rnage", "unknown key")


def test_an_unknown_setup_parameter_is_refused(write_study):
    path = write_study(('key = "front.arb_rocker_lever_m"', 'key = "front.arb_lever_m"'))
    _refused(path, "factors[1].key", "front.arb_lever_m")


def test_a_level_outside_the_parameters_range_is_refused(write_study):
    # setup.py allows static camber in [-6, 3] deg
    path = write_study(("levels = [-2.0, -1.0, 0.0]", "levels = [-7.0, 0.0]"))
    _refused(path, "factors[0].levels", "outside the allowed range")


def test_a_bad_damper_click_level_is_refused(write_study):
    path = write_study(('"C22 R22"', '"C29 R22"'))
    _refused(path, "factors[2].levels", "C29 R22")


def test_an_unknown_event_is_refused(write_study):
    path = write_study(
        ('kind = "lap"', 'kind = "event"\nevent = "skid_pad"'),
        ("track = ", "# track = "),
        ("step_m = 1.0", ""),
    )
    _refused(path, "analysis.event", "skidpad")


def test_a_target_goal_needs_its_target(write_study):
    path = write_study(('goal = "maximise"', 'goal = "target"'))
    _refused(path, "objectives[1].target")


def test_a_sobol_design_needs_a_power_of_two(write_study):
    clicks = '[[factors]]\nkey = "front.damper_clicks"\nlevels = ["C13 R13", "C22 R22"]\n'
    path = write_study((clicks, '[design]\ntype = "sobol"\nsamples = 12\n'))
    _refused(path, "design.samples", "power of two")


def test_a_missing_study_file_is_refused(tmp_path):
    _refused(tmp_path / "none.toml", None, "not found")


def test_constraints_read_tables_item_by_item(write_study):
    from fsae_mbs.studies.study_file import _constraint

    rule = _constraint("min_fz_n >= 30", 0, write_study())
    assert rule.holds({"min_fz_n.fl": 31.0, "min_fz_n.rl": 30.0}, passed=False)
    assert not rule.holds({"min_fz_n.fl": 31.0, "min_fz_n.rl": 29.9}, passed=True)
    assert not rule.holds({}, passed=True), "an absent metric cannot meet a constraint"
    assert _constraint("passed", 1, write_study()).holds({}, passed=True)


def test_the_command_refuses_a_wrong_key_naming_file_and_key(write_study, capsys):
    from fsae_mbs.cli import main

    path = write_study(('metric = "lap_time_s"', 'metrc = "lap_time_s"'))
    assert main(["study", "check", str(path)]) == 2
    error = capsys.readouterr().err
    assert str(path) in error and "'objectives[0].metrc'" in error


def test_the_command_counts_the_cases_of_a_good_file(write_study, capsys):
    from fsae_mbs.cli import main

    assert main(["study", "check", str(write_study())]) == 0
    assert "18 cases" in capsys.readouterr().out  # 3 cambers x 3 levers x 2 clicks


EVENTS_ANALYSIS = ('kind = "lap"\ntrack = "' + str(REPO / "tracks" / "fsae_skidpad.csv")
                   + '"\nstep_m = 1.0')  # fmt: skip
#: The lap study's objectives and constraint as metrics of a J-turn and a kerb strike.
EVENTS_METRICS = (
    ('metric = "lap_time_s"', 'metric = "j-turn.yaw_rate_response_time_s"'),
    ('metric = "max_lat_acc_g"', 'metric = "kerb-strike.max_side_slip_deg"'),
    ('"max_lat_acc_g >= 1.0"', '"kerb-strike.min_fz_fl_n > 0"'),
)


def test_an_events_analysis_names_each_event(write_study):
    study = load_study(
        write_study(
            (EVENTS_ANALYSIS, 'kind = "events"\nevents = ["j-turn", "kerb-strike"]'),
            *EVENTS_METRICS,
        )
    )
    assert study.analysis.events == ("j-turn", "kerb-strike")
    assert study.analysis.label == "j-turn + kerb-strike"


def test_an_unknown_event_in_the_list_is_refused_by_its_place(write_study):
    path = write_study((EVENTS_ANALYSIS, 'kind = "events"\nevents = ["j-turn", "j-trun"]'))
    _refused(path, "analysis.events[1]", "'j-trun'")


@pytest.mark.parametrize(
    ("old", "new", "key", "words"),
    [
        ('metric = "max_lat_acc_g"', 'metric = "max_lat_acc"', "objectives[1].metric",
         "gives no metric 'max_lat_acc': did you mean 'max_lat_acc_g'?"),
        ('"max_lat_acc_g >= 1.0"', '"max_lat_g >= 1.0"', "constraints[1]",
         "gives no metric 'max_lat_g'"),
        ('metric = "lap_time_s"', 'metric = "sector_tme_s.1"', "objectives[0].metric",
         "did you mean 'sector_time_s.1'?"),
    ],
)  # fmt: skip
def test_a_metric_the_analysis_does_not_give_is_refused(write_study, old, new, key, words):
    """Guards the metric check: an objective or constraint naming a metric the analysis
    does not give passed ``study check``, and ``study run`` stopped only after its first
    case, leaving study.json and an empty cases/. Now the file is refused as it is read,
    with the nearest name and every name the lap gives."""
    error = _refused(write_study((old, new)), key, words)
    assert "lap_time_s" in str(error) and "sector_time_s.<item>" in str(error)


def test_items_and_whole_tables_of_an_analysis_are_metrics(write_study):
    """A lap's sector times are a table: an item is an objective, the table a constraint."""
    path = write_study(
        ('metric = "lap_time_s"', 'metric = "sector_time_s.2"'),
        ('"max_lat_acc_g >= 1.0"', '"sector_time_s < 30"'),
    )
    study = load_study(path)
    assert study.objectives[0].metric == "sector_time_s.2"
    assert study.constraints[1].metric == "sector_time_s"


def test_study_check_and_run_refuse_an_unknown_metric_before_writing(write_study, tmp_path, capsys):
    """Exit 2 (bad input) for both, and no study folder written by the run."""
    from fsae_mbs.cli import main

    path = write_study(('metric = "max_lat_acc_g"', 'metric = "max_lat_acc"'))
    assert main(["study", "check", str(path)]) == 2
    assert "did you mean 'max_lat_acc_g'?" in capsys.readouterr().err
    out = tmp_path / "out"
    assert main(["study", "run", str(path), "--out", str(out), "--no-progress"]) == 2
    assert not out.exists()
