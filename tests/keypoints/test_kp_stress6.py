"""Issue 9, sixth stress round: a phone's conditions in the generator and the fuzz draws."""

from __future__ import annotations

import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import keypoints as kp
import keypoints.synthetic as ks
from keypoints.errors import ParameterError
from keypoints.stage import track_square_walker
from keypoints.synthetic.cases import case
from keypoints.synthetic.compare import height_rms_m
from keypoints.synthetic.fuzz import FUZZ_FPS, fuzz_spec
from keypoints.synthetic.phone import frame_instants_s, rolling_shutter, zoomed
from keypoints.tracking.clean import HELD_FRAMES, held_gap_frames


def test_frame_instants_jitter_bounded_ordered_and_own_stream() -> None:
    """±10 % of a frame, in time order, the nominal grid at 0, the same for the same seed."""
    fps = 30.0
    t = frame_instants_s(2000, fps, 0.1, seed=3)
    grid = np.arange(2000) / fps
    offset = (t - grid) * fps
    assert np.abs(offset).max() <= 0.1
    assert np.abs(offset).max() > 0.095  # uniform over ±0.1: 2000 draws reach its edge
    assert abs(offset.mean()) < 0.01  # SD of the mean 0.1/√3/√2000 = 0.0013
    assert np.all(np.diff(t) > 0)
    assert np.array_equal(frame_instants_s(2000, fps, 0.0, seed=3), grid)
    assert np.array_equal(t, frame_instants_s(2000, fps, 0.1, seed=3))


def test_vfr_keeps_the_other_draws_and_moves_points_by_their_speed() -> None:
    """The jitter is its own stream: confidences and missing points are unchanged; each point
    moves by at most its speed × 0.1 frame (+ the noise-free second-order term)."""
    spec = case("everything", 0)
    plain, vfr = ks.generate(spec), ks.generate(replace(spec, frame_time_jitter=0.1))
    for a, b in zip(plain.people, vfr.people, strict=True):
        assert np.array_equal(a[..., 2], b[..., 2])
    step = np.abs(np.diff(plain.walker_px, axis=0))  # px per frame, each side of a frame
    speed = np.maximum(step[:-1], step[1:])
    moved = np.abs(vfr.walker_px - plain.walker_px)[1:-1]
    fine = np.isfinite(speed) & np.isfinite(moved)
    assert np.mean(moved[fine] > 0.1 * speed[fine] + 0.05) < 0.01
    fast = fine & (speed > 5.0)
    assert np.median(moved[fast] / speed[fast]) == pytest.approx(0.05, abs=0.01)
    assert moved[fine].max() > 1.0  # the swing feet do move


def test_rolling_shutter_skews_by_row() -> None:
    """A point in row y is seen y / H of the readout later: top row unchanged, bottom fully."""
    early = np.array([[[100.0, 0.0], [100.0, 540.0], [100.0, 1080.0], [100.0, 2000.0]]])
    late = early + np.array([10.0, 0.0])
    out = rolling_shutter(early, late, 1080.0)
    np.testing.assert_allclose(out[0, :, 0], [100.0, 105.0, 110.0, 110.0])
    np.testing.assert_allclose(out[..., 1], early[..., 1])


def test_rolling_shutter_in_a_walk_moves_the_feet_by_speed_times_delay() -> None:
    """In a generated walk a point in row y is where the still camera sees it readout · y / H
    later: between this frame and the next (0.9 frame at 30 ms, 30 fps) by that fraction (to
    0.3 px on 99 % of points, 0.6 px at worst: the motion is not linear between frames)."""
    readout = 0.03
    spec = case("human_foot", 0)
    plain, skew = ks.generate(spec), ks.generate(replace(spec, rolling_shutter_s=readout))
    height = spec.camera.image_size_px[1]
    now, after = plain.walker_px[:-1], plain.walker_px[1:]
    fraction = readout * spec.fps * np.clip(now[..., 1:2] / height, 0, 1)
    err = np.abs(skew.walker_px[:-1] - (now + fraction * (after - now)))
    assert np.nanpercentile(err, 99) < 0.3 and np.nanmax(err) < 0.6
    assert np.nanmax(np.abs(skew.walker_px - plain.walker_px)) > 20.0  # the swing foot, ~4 m/s


def test_pixel_aspect_stretches_x_about_the_centre() -> None:
    """4:3 shown 16:9: x − cx × 4/3, y unchanged."""
    cam = ks.CameraSpec(px_per_m=250.0)
    points = np.array([[0.5, 0.2, 0.0], [-1.0, 1.5, 0.1]])
    square, wide = cam.project(points), replace(cam, pixel_aspect=4 / 3).project(points)
    np.testing.assert_allclose(wide[:, 0] - 960.0, 4 / 3 * (square[:, 0] - 960.0), atol=1e-9)
    np.testing.assert_allclose(wide[:, 1], square[:, 1], atol=1e-9)


def test_zoom_scales_about_the_centre_linearly() -> None:
    """Frame 0 unchanged, the last frame 1 + zoom times as far from the centre."""
    t = np.linspace(0.0, 4.0, 5)
    points = np.tile(np.array([[1060.0, 640.0]]), (5, 1, 1))
    out = zoomed(points, t, 0.1, (1920, 1080))
    np.testing.assert_allclose(out[:, 0, 0] - 960.0, 100.0 * np.array([1, 1.025, 1.05, 1.075,
                                                                        1.1]))
    np.testing.assert_allclose(out[:, 0, 1] - 540.0, 100.0 * np.array([1, 1.025, 1.05, 1.075,
                                                                        1.1]))


def test_spec_checks_the_phone_fields() -> None:
    """Jitter of half a frame or more would reorder frames; a negative readout is no sensor."""
    with pytest.raises(ParameterError, match="frame_time_jitter"):
        replace(case("human_foot"), frame_time_jitter=0.5)
    with pytest.raises(ParameterError, match="rolling_shutter_s"):
        replace(case("human_foot"), rolling_shutter_s=-0.01)


def test_fuzz_draws_reproduce_and_stay_in_their_ranges() -> None:
    """A seed gives the same spec and sequence; the draws stay in the stated ranges."""
    a, b = fuzz_spec(5), fuzz_spec(5)
    assert a.conditions == b.conditions
    first, again = ks.generate(a.spec), ks.generate(b.spec)
    assert all(np.array_equal(p, q) for p, q in zip(first.people, again.people, strict=True))
    assert fuzz_spec(6).conditions != a.conditions
    for seed in range(40):
        draw = fuzz_spec(seed)
        spec, cam = draw.spec, draw.spec.camera
        assert spec.fps in FUZZ_FPS and spec.clip_to_image and spec.seed == seed
        assert abs(np.degrees(cam.yaw_rad)) <= 10 and abs(np.degrees(cam.roll_rad)) <= 3
        assert 0.5 <= spec.noise_px <= 3.0 and 0 <= spec.leg_depth_m <= 0.12
        assert 0 <= spec.frame_time_jitter <= 0.1 and 0 <= spec.rolling_shutter_s <= 0.033
        assert 4.0 <= cam.distance_m <= 10.0 and cam.pixel_aspect in (1.0, 4 / 3)
        # framed: 0–1.85 m of body inside the picture's height
        half_m = 0.5 * cam.image_size_px[1] / cam.px_per_m
        assert half_m >= max(cam.height_m + 0.15, 1.85 - cam.height_m) - 1e-9


def _extract(spec: ks.SequenceSpec, folder: Path, clean: kp.CleanParams | None = None
             ) -> tuple[kp.StanceTrajectories, ks.Sequence]:
    """Write a spec, read it, track it as the pipeline does (`track_square_walker`) and extract
    its stances (warnings silenced), the subject's leg length given (as ``--leg-length-m``)."""
    sequence = ks.generate(spec)
    ks.write_openpose(sequence, folder)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        tracks = track_square_walker(kp.read_openpose(folder, fps=spec.fps), clean)
        params = kp.TrajectoryParams(subject_leg_length_m=spec.leg_length_m)
        return kp.extract_trajectories(tracks, params), sequence


def _matched(traj: kp.StanceTrajectories, truth: ks.Truth) -> dict[str, tuple[int, int]]:
    """Per leg: (true complete stances, found ones within 0.1 s of a true one)."""
    out = {}
    for leg in "LR":
        true = [(a, b) for lg, a, b in truth.stances if lg == leg]
        found = [s for s in traj.stances if s.leg == leg]
        out[leg] = (len(true), sum(any(abs(s.t_s[0] - a) <= 0.1 and abs(s.t_s[-1] - b) <= 0.1
                                       for a, b in true) for s in found))
    return out


def test_held_runs_bridged_in_frames() -> None:
    """At 24 fps 0.2 s is 4 frames: a 5-frame hold is bridged all the same (6 frames)."""
    assert held_gap_frames(0.2, 24.0) == HELD_FRAMES == 6
    assert held_gap_frames(0.2, 30.0) == 6 and held_gap_frames(0.2, 60.0) == 12


def test_held_points_at_24fps_keep_every_stance(tmp_path: Path) -> None:
    """`held_points` at 24 fps, seed 1 (2 % of points a frame held 2–5 frames): before, the
    unbridged 5-frame holds split stances (L 2 of 3, R 3 of 4 found); now all found."""
    spec = replace(case("held_points", 1), fps=24.0)
    traj, sequence = _extract(spec, tmp_path)
    assert _matched(traj, sequence.truth) == {"L": (3, 3), "R": (4, 4)}
    assert height_rms_m(traj, sequence.truth) < 0.003  # 2.00 mm (1.5 px t jitter: 2 mm target)


def test_fuzz_38_keeps_every_stance(tmp_path: Path) -> None:
    """Fuzz draw 38 (24 fps, held points 1.9 %, 0.75 px correlated jitter, a rolling shutter):
    before, 1 of 3 left stances; now 3 of 3 on each leg, heights within the 4 mm bound."""
    traj, sequence = _extract(fuzz_spec(38).spec, tmp_path)
    assert _matched(traj, sequence.truth) == {"L": (3, 3), "R": (3, 3)}
    assert height_rms_m(traj, sequence.truth) < 0.004  # 3.78 mm


@pytest.mark.xfail(strict=True, reason="two holds in a row (8–9 frames at 24 fps, 0.35 s) are "
                   "not bridged: `held_points` at 24 fps seed 2 finds 2 of 3 left stances")
def test_chained_holds_at_24fps_keep_every_stance(tmp_path: Path) -> None:
    spec = replace(case("held_points", 2), fps=24.0)
    traj, sequence = _extract(spec, tmp_path)
    assert _matched(traj, sequence.truth) == {"L": (3, 3), "R": (4, 4)}


def test_anamorphic_pixels_are_found_or_refused(tmp_path: Path) -> None:
    """Non-square pixels (4:3 shown 16:9): before, heights 34.2 mm RMS on human_foot seed 0
    (the stretched x read as a foot rolling on a line 34 mm low); now the pixel aspect is
    found from the thigh and shank (1.339 ± 0.005, `keypoints.aspect`) and x divided by it:
    1.69 mm, every stance (``correct_aspect``, the default)."""
    spec = case("human_foot", 0)
    spec = replace(spec, camera=replace(spec.camera, pixel_aspect=4 / 3))
    traj, sequence = _extract(spec, tmp_path, kp.CleanParams())
    assert height_rms_m(traj, sequence.truth) < 0.004
    assert _matched(traj, sequence.truth) == {"L": (3, 3), "R": (3, 3)}


@pytest.mark.xfail(strict=True, reason="a 10 % zoom over the clip moves the floor's row by "
                   "~4 px (15 mm) within a stance: human_foot seed 0 heights 6.2 mm RMS (2.0 "
                   "without), profile 10.7 mm, called plausible")
def test_zoom_keeps_the_heights(tmp_path: Path) -> None:
    traj, sequence = _extract(replace(case("human_foot", 0), zoom=0.1), tmp_path)
    assert height_rms_m(traj, sequence.truth) < 0.004


def _fuzz_17_reduced() -> ks.SequenceSpec:
    """Fuzz draw 17 reduced to what keeps its failure: straight legs at 25 fps, a ghost far
    leg (3–8 frames at each crossing), a 29 ms rolling shutter, 0.125 s correlated jitter."""
    spec = fuzz_spec(17).spec
    camera = replace(spec.camera, pixel_aspect=1.0, k1=0.0, yaw_rad=0.0, roll_rad=0.0)
    return replace(spec, camera=camera, bystander=False, hold_rate=0.0, dropout=0.0,
                   leg_depth_m=0.0, foot=case("human_foot").foot)


@pytest.mark.xfail(strict=True, reason="ghost far leg + rolling shutter + correlated jitter "
                   "(any two of them pass): the far leg's stances taken for the near leg's, L 0 "
                   "of 3 and R 0 of 2 matched, heights 102 mm RMS (the full draw 17: 51 mm, "
                   "leg angle 14.6°, a foot called plausible)")
def test_ghost_with_shutter_and_correlated_jitter(tmp_path: Path) -> None:
    traj, sequence = _extract(_fuzz_17_reduced(), tmp_path)
    assert _matched(traj, sequence.truth) == {"L": (3, 3), "R": (2, 2)}


@pytest.mark.xfail(strict=True, reason="fuzz draw 7 (23.976 fps, straight legs, sticky feet, a "
                   "25 ms rolling shutter, 0.13 s correlated 2 px jitter, swaps, a bystander): "
                   "L 0 of 4 and R 1 of 3 matched, heights 62.7 mm RMS, leg angle 21.5° (through "
                   "the CLI: a foot called plausible); without the sticking 23.6 mm, without "
                   "the shutter 25.5 mm")
def test_sticky_feet_with_shutter_and_correlated_jitter(tmp_path: Path) -> None:
    traj, sequence = _extract(fuzz_spec(7).spec, tmp_path)
    assert _matched(traj, sequence.truth) == {"L": (4, 4), "R": (3, 3)}
    assert height_rms_m(traj, sequence.truth) < 0.004


def _foot_json(spec: ks.SequenceSpec, root: Path) -> dict[str, object]:
    """Run a spec through ``run-pipeline --until foot`` (``--fps``, ``--leg-length-m`` given);
    return its ``fit.json``."""
    import json

    from typer.testing import CliRunner

    from pipeline.cli import app

    folder = root / "seq"
    ks.write_openpose(ks.generate(spec), folder)
    result = CliRunner().invoke(app, [str(folder), "--data-dir", str(root / "data"), "--until",
                                      "foot", "-q", "--fps", str(spec.fps),
                                      "--leg-length-m", str(spec.leg_length_m)])
    assert result.exit_code == 0, result.output
    info = json.loads((root / "data" / "seq" / "foot" / "fit.json").read_text())
    assert isinstance(info, dict)
    return info


def test_fuzz_3_anamorphic_pixels_are_corrected_and_said(tmp_path: Path) -> None:
    """Fuzz draw 3 (4:3 pixels shown 16:9): x divided by the estimated aspect (1.338 ± 0.016),
    the foot 274 mm for a true 290 (left as read: profile 31.8 mm from the truth, now 5.2).
    Its ``confidence`` names the estimate, as a reason that keeps the foot from "good": x is
    only as right as the estimate."""
    info = _foot_json(fuzz_spec(3).spec, tmp_path)
    assert info["plausible"] is True
    assert info["confidence"] in ("uncertain", "poor")
    reasons = info["confidence_reasons"]
    assert isinstance(reasons, list)
    assert any(r.startswith("input: pixels estimated non-square: pixel aspect 1.3")
               for r in reasons)
    length = info["foot_length_m"]
    assert isinstance(length, float)
    assert length == pytest.approx(0.290, rel=0.15)  # the bench's "far off" bound


def test_fuzz_7_runaway_toe_is_poor(tmp_path: Path) -> None:
    """Fuzz draw 7 (sticky feet, a rolling shutter, correlated jitter): a toe far beyond what
    the stances' inner samples fix must never pass as a good foot.

    Until trajectory 20 its first stance was put on the wrong leg and the next one lost (5
    stances): a 245 mm foot, plausible, "poor" with the length's SD. With both legs right (6
    of the truth's 7 stances, all but the last) the toe runs out to 323 mm, of
    which the stances fix 55 mm: over the human range and not excused by the data, so it is
    implausible, and "poor" says so first."""
    info = _foot_json(fuzz_spec(7).spec, tmp_path)
    assert info["stance_count"] == 6
    assert info["confidence"] == "poor"
    assert info["plausible"] is False
    warnings = info["warnings"]
    assert isinstance(warnings, list)
    assert warnings[0].startswith("foot length fixed by the stances")
    reasons = info["confidence_reasons"]
    assert isinstance(reasons, list)
    assert reasons[0].startswith("implausible: foot length fixed by the stances")
