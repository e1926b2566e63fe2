"""The summary table's gait rows: the kind of instability and how the perturbed starts ended."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from pipeline.summary import gait_rows, markdown_table


def _study(multipliers, *, stable=False, failures=("", "step 1: flight", "step 0: wrong_foot",
                                                    "step 2: wrong_foot"), period_two=None):
    mults = np.asarray(multipliers, dtype=complex)
    return SimpleNamespace(
        found=True, stable=stable, multipliers=mults,
        max_abs_multiplier=float(np.abs(mults).max()), step_length_m=0.8, step_period_s=1.3,
        speed_m_s=0.62, converged=sum(not f for f in failures), starts=len(failures),
        max_friction_ratio=0.4, friction_coefficient=0.5, slips=False,
        friction_normal_threshold_n=13.0, slip_onset_normal_n=0.0, slip_onset_t_s=float("nan"),
        forces=np.array([[0.0, 0.0, 1300.0, 200.0, 0.15], [0.1, 0.0, 0.0, -14.5, np.nan]]),
        search={"start_failures": list(failures)}, period_two=period_two or {})


def _row(study, name):
    return dict(gait_rows(study))[name]


def test_flip_instability_is_named_with_its_multiplier():
    study = _study([-4.56, 0.014, -0.002, 0.0])
    assert _row(study, "stable") == (
        "no: flip (period-doubling) instability, multiplier -4.560 outside the unit circle")


def test_diverging_and_complex_modes():
    assert "a diverging mode, multiplier +1.254" in _row(_study([1.2545, 0.3]), "stable")
    pair = _study([0.3 + 1.1j, 0.3 - 1.1j, 0.01])
    assert _row(pair, "stable").startswith("no: a complex pair of modulus 1.140")


def test_stable_gait_and_the_starts():
    study = _study([-0.2 + 0.4j, -0.2 - 0.4j, 0.1], stable=True, failures=("", "", "", ""))
    assert _row(study, "stable") == "yes"
    assert _row(study, "converged from") == "4 of 4 perturbed starts"


def test_failed_starts_are_counted_by_reason():
    row = _row(_study([-4.56]), "converged from")
    assert row == "1 of 4 perturbed starts (failed: flight 1, wrong_foot 2)"
    assert "\\|" not in markdown_table([("converged from", row)])


def test_period_two_row_only_when_searched():
    assert "period-2 gait" not in dict(gait_rows(_study([0.5])))
    found = {"found": True, "stable": False, "attempts": 6, "max_abs_multiplier": 51.31,
             "step_lengths_m": [0.78246, 0.94762], "floquet_multipliers": [[-51.31, 0.0]]}
    assert _row(_study([-6.3], period_two=found), "period-2 gait") == (
        "unstable: steps 0.782 m and 0.948 m, max |λ| 51.3")
    none = {"found": False, "stable": False, "attempts": 8, "reason": "no period-2 gait: x"}
    assert _row(_study([-6.3], period_two=none), "period-2 gait") == "none: no period-2 gait: x"


def test_slip_verdicts_say_how_loaded_the_foot_is():
    study = _study([-4.56])
    assert _row(study, "slip") == "no: |F_T| < μ F_N wherever the foot is loaded"
    assert _row(study, "max friction ratio") == "0.400 vs μ = 0.5 (where F_N ≥ 13 N)"
    study.slip_onset_normal_n = 7.1
    assert _row(study, "slip") == ("no while F_N ≥ 13 N; the foot slides only where F_N ≤ "
                                   "7.1 N (0.5 % of the peak: lifting off or landing)")
    study.slips, study.slip_onset_normal_n, study.slip_onset_t_s = True, 15.6, 1.2875
    assert _row(study, "slip") == ("yes: |F_T| reaches μ F_N with F_N up to 15.6 N (1.2 % of "
                                   "the peak), first at t = 1.29 s")


def test_an_unsettled_foot_fit_is_said_in_the_summary():
    from pipeline.summary import foot_rows

    report = {"gamma_roll_start_rad": -0.3, "gamma_roll_end_rad": 0.3, "rmse_m": 4e-4,
              "max_error_m": 9e-4, "rotation_rad": -0.3, "converged": False, "iterations": 50}
    fit = SimpleNamespace(fit_json=lambda: report)
    assert dict(foot_rows(fit))["foot fit error"] == (
        "RMS 0.4 mm, max 0.9 mm; not converged in 50 iterations (last iterate)")
    report["converged"] = True
    assert dict(foot_rows(fit))["foot fit error"] == "RMS 0.4 mm, max 0.9 mm"


def test_the_shape_rows_give_each_measure_its_sd_and_a_near_limit_line():
    from pipeline.summary import foot_rows

    near = ("roll-over radius 136 ± 36 mm is near the human range's lower limit 147 mm (0.3 SD "
            "below it, within 2 SD: plausible)")
    report = {"gamma_roll_start_rad": -0.1, "gamma_roll_end_rad": 0.5, "rmse_m": 0.01,
              "max_error_m": 0.03, "rotation_rad": -0.4, "plausible": True,
              "foot_length_m": 0.2768, "foot_length_sd_m": 0.0512, "ankle_height_m": 0.093,
              "ankle_height_sd_m": float("nan"), "rollover_radius_m": 0.136,
              "rollover_radius_sd_m": 0.036, "warnings": ["toe end uncertain: ±56 mm", near]}
    rows = dict(foot_rows(SimpleNamespace(fit_json=lambda: report)))
    assert rows["foot length / ankle height"] == "276.8 ± 51.2 mm / 93.0 mm"  # NaN SD: none
    assert rows["roll-over radius"] == "136.0 ± 36.0 mm"
    assert rows["foot plausible"] == "yes; " + near  # the end's line is not a verdict
    del report["rollover_radius_sd_m"]  # a fit.json from before the SDs
    assert dict(foot_rows(SimpleNamespace(fit_json=lambda: report)))["roll-over radius"] == \
        "136.0 mm"


def test_a_walk_there_and_back_names_both_ways_with_their_stances():
    from pipeline.summary import trajectory_rows

    stance = SimpleNamespace(leg="L", duration_s=0.6)

    def direction_row(**info):
        traj = SimpleNamespace(stances=[stance], info=SimpleNamespace(
            px_per_m=300.0, scale_method="thigh + shank", **info))
        return dict(trajectory_rows(traj))["walking direction"]

    both = {"left_to_right": 4, "right_to_left": 3}
    assert direction_row(direction="left_to_right", stances_by_direction=both) == \
        "left to right (4 stances), right to left (3 stances)"
    assert direction_row(direction="right_to_left",
                         stances_by_direction={"right_to_left": 5}) == "right to left"
    assert direction_row(direction="right_to_left") == "right to left"  # an older trajectory.json
