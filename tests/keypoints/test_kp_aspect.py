"""Issue 9: non-square pixels found from the walker's thigh and shank, and corrected."""

from __future__ import annotations

import tarfile
import warnings
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import keypoints as kp
import keypoints.synthetic as ks
from keypoints.aspect import AspectEstimate, estimate_pixel_aspect, stretch_x
from keypoints.errors import ParameterError
from keypoints.stage import track_square_walker
from keypoints.synthetic.cases import case
from keypoints.synthetic.fuzz import fuzz_spec

NAMES = ("LHip", "LKnee", "LAnkle", "RHip", "RKnee", "RAnkle")


def _swinging_legs(aspect: float, n: int = 300, noise_px: float = 0.0, seed: int = 0
                   ) -> np.ndarray:
    """Two legs of 120 / 115 px (L) and 118 / 113 px (R) segments, thigh ±25°, shank ±40°
    from vertical at 1 Hz (the legs in antiphase), hip walking at 80 px/s, the distance
    scale falling 10 % over the clip; x stretched by ``aspect`` about column 960."""
    t = np.arange(n) / 30.0
    scale = 1.0 - 0.1 * t / t[-1]
    xy = np.zeros((n, 6, 2))
    for leg, (thigh, shank, phase) in enumerate(((120.0, 115.0, 0.0), (118.0, 113.0, np.pi))):
        a_thigh = np.radians(25.0) * np.sin(2 * np.pi * t + phase)
        a_shank = np.radians(40.0) * np.sin(2 * np.pi * t + phase - 0.6)
        hip = np.column_stack([500.0 + 80.0 * t, np.full(n, 400.0)])
        knee = hip + scale[:, None] * thigh * np.column_stack([np.sin(a_thigh), np.cos(a_thigh)])
        ankle = knee + scale[:, None] * shank * np.column_stack([np.sin(a_shank),
                                                                 np.cos(a_shank)])
        xy[:, 3 * leg:3 * leg + 3] = np.stack([hip, knee, ankle], axis=1)
    xy = xy + np.random.default_rng(seed).normal(0.0, noise_px, xy.shape)
    return stretch_x(xy, aspect, 960.0)


@pytest.mark.parametrize("aspect", [1.0, 4 / 3, 0.75, 1.1])
def test_noise_free_segments_give_the_aspect_exactly(aspect: float) -> None:
    """Rigid segments, a smooth distance scale (a cubic fits the linear one exactly): the
    model is exact, so a is recovered to the solver's tolerance."""
    est = estimate_pixel_aspect(_swinging_legs(aspect), NAMES)
    assert est.aspect == pytest.approx(aspect, rel=1e-6)
    assert est.spread_fitted < 1e-6 < est.spread_square or aspect == 1.0


@pytest.fixture(scope="module")
def noisy_draws() -> list[AspectEstimate]:
    """20 independent draws of 2 px noise on the 4:3-stretched legs (seeds 0–19)."""
    return [estimate_pixel_aspect(_swinging_legs(4 / 3, noise_px=2.0, seed=s), NAMES)
            for s in range(20)]


def test_noisy_segments_within_their_standard_error(noisy_draws: list[AspectEstimate]
                                                    ) -> None:
    """2 px noise on 115-px segments: a within 4 SE; the SE itself within a factor 2 of the
    spread of 20 independent draws (the jackknife is a fair account of the noise; measured
    median SE / SD 1.32)."""
    values = np.array([d.aspect for d in noisy_draws])
    ses = np.array([d.se for d in noisy_draws])
    assert np.all(np.abs(values - 4 / 3) < 4 * ses)
    assert 0.5 < np.median(ses) / values.std(ddof=1) < 2.0


@pytest.mark.parametrize("aspect", [1.0, 0.75])
def test_noisy_segments_scale_with_the_aspect(aspect: float,
                                              noisy_draws: list[AspectEstimate]) -> None:
    """The same noise stretched by another aspect (square, or squeezed): the estimate scales
    with it, so its relative error and relative SE are the 4:3 draws' within 0.1 SE (the
    stretch is a change of the fitted unknown, up to the solver's tolerance; measured: over
    20 draws at 1, 4/3 and 0.75 the median SE / SD is 1.315 at all three). Two seeds here:
    the 4:3 calibration above then holds at this aspect too (the 20 draws at each aspect:
    ``python tests/benchmarks/bench_aspect.py``)."""
    for seed in (0, 1):
        est = estimate_pixel_aspect(_swinging_legs(aspect, noise_px=2.0, seed=seed), NAMES)
        ref = noisy_draws[seed]
        assert abs(np.log(est.aspect / aspect) - np.log(ref.aspect * 3 / 4)) < 0.1 * ref.se
        assert est.se / est.aspect == pytest.approx(ref.se / ref.aspect, rel=0.1)
        assert abs(est.aspect - aspect) < 4 * est.se


def test_swaps_and_dropouts_do_not_move_it() -> None:
    """5 % of frames with the lower legs swapped (knee–ankle vectors across legs) and 20 % of
    keypoints missing: the robust fit keeps a within 4 SE of the truth."""
    xy = _swinging_legs(4 / 3, noise_px=1.0, seed=3)
    rng = np.random.default_rng(4)
    swapped = rng.random(len(xy)) < 0.05
    xy[np.ix_(swapped, [2, 5])] = xy[np.ix_(swapped, [5, 2])]
    xy[rng.random(xy.shape[:2]) < 0.2] = np.nan
    est = estimate_pixel_aspect(xy, NAMES)
    assert abs(est.aspect - 4 / 3) < 4 * est.se


def test_too_few_segments_give_no_estimate() -> None:
    """No leg keypoints: NaN aspect, infinite SE, never significant."""
    est = estimate_pixel_aspect(np.full((100, 6, 2), np.nan), NAMES)
    assert np.isnan(est.aspect) and est.se == np.inf and not est.significant(0.03, 4.0)


def test_decision_needs_both_the_tolerance_and_the_se() -> None:
    """Significant only when a ± k SE lies wholly outside 1 ± tolerance (in log)."""
    assert AspectEstimate(4 / 3, 0.003, 500, 0.04, 0.01).significant(0.03, 4.0)
    assert not AspectEstimate(1.02, 0.001, 500, 0.01, 0.01).significant(0.03, 4.0)
    assert not AspectEstimate(1.12, 0.03, 500, 0.02, 0.01).significant(0.03, 4.0)
    with pytest.raises(ParameterError, match="pixel_aspect"):
        kp.CleanParams(pixel_aspect=0.0)


@pytest.fixture(scope="module")
def raw_of(tmp_path_factory: pytest.TempPathFactory
           ) -> Callable[[str, float], tuple[kp.RawFrames, ks.Sequence]]:
    """A generated case at a pixel aspect, written and read back (once per module)."""
    done: dict[tuple[str, float], tuple[kp.RawFrames, ks.Sequence]] = {}

    def raw(name: str, aspect: float) -> tuple[kp.RawFrames, ks.Sequence]:
        if (name, aspect) not in done:
            spec = case(name, 0)
            spec = replace(spec, camera=replace(spec.camera, pixel_aspect=aspect))
            sequence = ks.generate(spec)
            folder = tmp_path_factory.mktemp(name)
            ks.write_openpose(sequence, folder)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                done[name, aspect] = kp.read_openpose(folder, fps=spec.fps), sequence
        return done[name, aspect]
    return raw


@pytest.mark.parametrize("name", ["human_foot", "knee_flexion", "noise_3", "fps_24"])
@pytest.mark.parametrize("aspect", [1.0, 4 / 3, 0.75, 1.1])
def test_generator_aspect_within_its_se(raw_of, name: str, aspect: float) -> None:
    """The walker's track gives the camera's pixel aspect within 4 SE (measured: at most
    2.8 SE; 0.5 % bias at 1.5 px noise, SE 0.3 %; at 3 px SE 1.2 %)."""
    raw, _ = raw_of(name, aspect)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        tracks = kp.track_walker(raw)
    est = estimate_pixel_aspect(tracks.xy_px, tracks.names, ~tracks.filled)
    assert abs(np.log(est.aspect / aspect)) < 4 * est.se / est.aspect
    assert est.se < 0.015
    assert est.significant(0.03, 4.0) == (aspect != 1.0)


@pytest.mark.parametrize("name", ["human_foot", "yaw", "approaching", "oblique_25",
                                  "high_camera", "everything"])
def test_square_pixels_change_nothing(raw_of, name: str) -> None:
    """Square pixels (even a 25° yaw or a pitched camera, which squeeze one axis of the
    walker's plane by up to 13 %, within their SE): the very track `track_walker` gives."""
    raw, _ = raw_of(name, 1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no correction warning
        warnings.filterwarnings("ignore", message="(?!non-square)")
        plain, square = kp.track_walker(raw), track_square_walker(raw)
    assert square.info == plain.info
    for field in ("xy_px", "xy_raw_px", "confidence", "filled", "frame"):
        assert np.array_equal(getattr(square, field), getattr(plain, field), equal_nan=True)


def test_anamorphic_pixels_corrected_with_a_note(raw_of) -> None:
    """4:3 shown 16:9: a warning and a ``source_notes`` line name the estimate; the corrected
    x is the true one within the estimate's SE (0.3 % of the walker's span)."""
    raw, _ = raw_of("human_foot", 4 / 3)
    square_raw, _ = raw_of("human_foot", 1.0)
    with pytest.warns(UserWarning,
                      match=r"pixels estimated non-square: pixel aspect 1\.3\d+ \(estimat"):
        tracks = track_square_walker(raw)  # correct_aspect is the default
    assert "pixel aspect 1.3" in tracks.info.source_notes[-1]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        truth = kp.track_walker(square_raw)
    _, mine, true = np.intersect1d(tracks.frame, truth.frame, return_indices=True)
    x, x_true = tracks.point("MidHip")[mine, 0], truth.point("MidHip")[true, 0]
    seen = np.isfinite(x) & np.isfinite(x_true)
    x, x_true = x[seen], x_true[seen]
    span = x_true.max() - x_true.min()
    slope = np.polyfit(x_true - x_true.mean(), x - x.mean(), 1)[0]
    assert slope == pytest.approx(1.0, abs=0.012)  # 4 SE of 0.3 %
    assert span > 500.0


def test_an_estimated_aspect_is_only_warned_of_without_correct_aspect(raw_of) -> None:
    """``correct_aspect=False``: a significant estimate is said (a warning naming the value to
    give, a ``source_notes`` line) and x is left as read: `track_walker`'s keypoints."""
    raw, _ = raw_of("human_foot", 4 / 3)
    with pytest.warns(UserWarning, match=r"pixels look non-square: pixel aspect 1\.3\d+ .*"
                      r"set pixel_aspect = 1\.3\d+ under \[keypoints\]"):
        tracks = track_square_walker(raw, kp.CleanParams(correct_aspect=False))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        plain = kp.track_walker(raw)
    assert np.array_equal(tracks.xy_px, plain.xy_px, equal_nan=True)
    assert tracks.info.source_notes[:-1] == plain.info.source_notes
    assert "x left as read" in tracks.info.source_notes[-1]


def test_given_aspect_is_used_and_one_switches_it_off(raw_of) -> None:
    """``pixel_aspect`` given: that value, no estimate; 1: never corrected."""
    raw, _ = raw_of("human_foot", 4 / 3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        off = track_square_walker(raw, kp.CleanParams(pixel_aspect=1.0))
        given = track_square_walker(raw, kp.CleanParams(pixel_aspect=4 / 3))
        plain = kp.track_walker(raw)
    assert off.info == plain.info and np.array_equal(off.xy_px, plain.xy_px, equal_nan=True)
    assert "pixel aspect 1.3333 (given)" in given.info.source_notes[-1]


REAL = Path(__file__).resolve().parents[2].parent / "shared" / "real"


def test_real_clip_is_left_alone(tmp_path: Path) -> None:
    """The shared real clip (MediaPipe keypoints, a 1280 × 720 video): its thigh and shank
    disagree (1.46 and 1.15 alone, Birge ratio 1.5), so its 1.22 is within 4 inflated SE of
    1 and its track is `track_walker`'s own (its foot: 5 stances, 277 mm, plausible)."""
    archive = REAL / "sports2d_demo4_keypoints.tar.gz"
    if not archive.is_file():
        pytest.skip(f"{archive} is absent (the shared real clip is not in this checkout)")
    with tarfile.open(archive) as tar:
        tar.extractall(tmp_path, filter="data")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        raw = kp.read_openpose(tmp_path / "sports2d_demo4", fps=30.0)
        plain = kp.track_walker(raw)
    est = estimate_pixel_aspect(plain.xy_px, plain.names, ~plain.filled)
    assert est.birge_ratio > 1.2 and not est.significant(0.03, 4.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warnings.filterwarnings("ignore", message="(?!non-square)")
        square = track_square_walker(raw)
    assert square.info == plain.info
    assert np.array_equal(square.xy_px, plain.xy_px, equal_nan=True)


@pytest.mark.parametrize(("seed", "anamorphic"), [(12, True), (53, True), (8, False),
                                                  (43, False)])
def test_fuzz_draws(tmp_path: Path, seed: int, anamorphic: bool) -> None:
    """Fuzz draws (issue 9, sixth round): 12 (4:3 → 16:9, 25 fps, 2.1 px) and 53 (60 fps,
    2.9 px, 5° yaw) found within 4 SE; 8 and 43, square pixels read as 1.080 ± 0.023 and
    1.067 ± 0.024 (the draws 0–59 farthest from 1 in SE), left alone. Over draws 0–59: all 8
    anamorphic ones found, none of the 52 others."""
    spec = fuzz_spec(seed).spec
    assert (spec.camera.pixel_aspect != 1.0) == anamorphic
    ks.write_openpose(ks.generate(spec), tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        tracks = kp.track_walker(kp.read_openpose(tmp_path, fps=spec.fps))
    est = estimate_pixel_aspect(tracks.xy_px, tracks.names, ~tracks.filled)
    assert est.significant(0.03, 4.0) == anamorphic
    if anamorphic:  # (the square draws 8 and 43 are 3.7 and 2.9 SE from 1: yaw, shutter)
        assert abs(np.log(est.aspect / (4 / 3))) < 4 * est.se / est.aspect
