"""The shared real clip transformed as other real clips would present it (issue 9, item 8).

Each variant (`real_variants`, next to this file) has a known right answer from the original:
a mirrored, shifted, rescaled, rolled, relabelled or bystander-crowded clip must give the same
stances (events within one frame period; the legs exchanged by a label swap) and the same foot;
a time-reversed clip walks forward in its (formerly backward) second half; a backward-only crop
is refused with a message naming why. The foot's tolerance is the original's own stance
bootstrap: its heel and toe SDs (measured 20 and 58 mm, `bench_real_variants.py`), or less
where the transformation is exact in the geometry (a shift, a uniform scale: the same numbers
up to px round-off in the reader's thresholds).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np
import pytest
import real_variants as rv

import keypoints as kp
import keypoints.synthetic as ks
from footdesign import Plausibility, fit_foot_stances
from keypoints.synthetic.cases import case


@pytest.fixture(scope="module")
def frames(tmp_path_factory: pytest.TempPathFactory) -> list:
    archive = rv.REAL / f"{rv.CLIP}_keypoints.tar.gz"
    if not archive.is_file():
        pytest.skip(f"{archive} is absent (the shared real clip is not in this checkout)")
    return rv.read_frames(rv.extract_clip(tmp_path_factory.mktemp("real"), archive))


@dataclass
class Run:
    """One variant read and tracked, once per module (tests share it); its stances on demand."""

    tracks: kp.KeypointTracks
    warned: tuple[str, ...]

    @cached_property
    def traj(self) -> kp.StanceTrajectories:
        """The variant's stances (`extract_trajectories` of its tracks)."""
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return kp.extract_trajectories(self.tracks)

    def foot(self) -> Plausibility:
        """The foot's measures (`foot_length_m`, `ankle_height_m`) without the bootstrap.

        Both are the full fit's geometry (`footdesign.plausibility.assess`: from the profile
        and its foot angles); the stance bootstrap only adds their SDs, so a fit without it
        gives the same two numbers, bit for bit (checked on the original, the mirror and
        fps15), in a fifth of the time.
        """
        return fit_foot_stances(self.traj.stances, bootstrap_replicates=0).plausibility


def _run(frames: list, folder: Path, fps: float = 30.0) -> Run:
    """Read and track `frames` (written to `folder`); the warnings said on the way."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        raw = kp.read_openpose(rv.write_frames(frames, folder), fps=fps)
        tracks = kp.track_walker(raw, kp.CleanParams())
    return Run(tracks, tuple(str(w.message) for w in caught))


@pytest.fixture(scope="module")
def runs(frames: list, tmp_path_factory: pytest.TempPathFactory
         ) -> Callable[[str], Run]:
    """The run of a named variant of `real_variants.VARIANTS`, computed once per module."""
    variants = {v.name: v for v in rv.VARIANTS}
    done: dict[str, Run] = {}

    def run(name: str) -> Run:
        if name not in done:
            variant = variants[name]
            done[name] = _run(variant.make(frames), tmp_path_factory.mktemp(name),
                              fps=variant.fps_hz)
        return done[name]
    return run


def _events(traj: kp.StanceTrajectories) -> list[tuple[str, int, int]]:
    return [(e["leg"], e["heel_strike_frame"], e["toe_off_frame"])
            for e in traj.info.stance_events]


@pytest.fixture(scope="module")
def original(runs: Callable[[str], Run]) -> tuple[kp.StanceTrajectories, Plausibility]:
    run = runs("original")
    return run.traj, run.foot()


def _same_events(found: list, expected: list, *, swap_legs: bool = False) -> None:
    """Same stances, each event within one frame period (the events' own resolution)."""
    other = {"L": "R", "R": "L"}
    assert len(found) == len(expected), (found, expected)
    for (leg, hs, to), (leg0, hs0, to0) in zip(found, expected, strict=True):
        assert leg == (other[leg0] if swap_legs else leg0)
        assert abs(hs - hs0) <= 1 and abs(to - to0) <= 1, ((leg, hs, to), (leg0, hs0, to0))


#: The camera-placement variants (`real_variants.VARIANTS`) and the fraction of the original's
#: bootstrap SD their foot may move by. Of the uniform scales only the extremes, ×0.25 and ×4
#: (a 84- and a 1343-px walker): ×0.5 and ×2 lie between them (their rows:
#: ``python tests/benchmarks/bench_real_variants.py --variants scale05 scale2``); all five
#: are tracked in `test_the_scale_does_not_change_the_swap_correction`.
GEOMETRIC = {"mirror": 1.0, "scale025": 0.25, "scale4": 0.25, "shift": 0.25, "roll2deg": 1.0}
#: The original's stance bootstrap SDs of the foot's heel and toe ends (m), measured by the
#: foot stage (30 replicates, foot stage 13: ±24.4 / ±68.0 mm): the band a transformation that
#: keeps the walk may move them in.
HEEL_SD_M, TOE_SD_M = 0.024, 0.068


@pytest.mark.parametrize("name", sorted(GEOMETRIC))
def test_geometric_variants_keep_stances_and_foot(name: str, runs, original) -> None:
    """The walk seen by another camera placement: the same stances, the same foot in metres.

    Tolerance: `fraction` of the original's bootstrap SD of the heel and toe ends (1 for the
    mirror and the roll, which change the keypoints' noise against the image axes; 1/4 for
    the exact shift and scales).
    """
    fraction = GEOMETRIC[name]
    traj0, check0 = original
    run = runs(name)
    _same_events(_events(run.traj), _events(traj0))
    expected = "left_to_right" if name == "mirror" else "right_to_left"
    assert run.traj.info.direction == expected
    check = run.foot()
    length_sd = math.hypot(HEEL_SD_M, TOE_SD_M)
    assert abs(check.foot_length_m - check0.foot_length_m) <= fraction * length_sd
    assert abs(check.ankle_height_m - check0.ankle_height_m) <= fraction * HEEL_SD_M


def test_the_scale_does_not_change_the_swap_correction(runs) -> None:
    """The swap costs are in units of the clip's own residual scale: ×0.25 to ×4 (a 84- to
    1343-px walker, 320p to 4K) correct the same frames, exactly (a pure rescale)."""
    counts = [runs(name).tracks.info.swaps_corrected
              for name in ("scale025", "scale05", "original", "scale2", "scale4")]
    assert len(set(counts)) == 1, counts


@pytest.mark.parametrize("name", ["bystander", "truncated", "conf03"])
def test_detector_variants_keep_stances(name: str, runs, original) -> None:
    """A small far bystander, a corrupt frame, another detector's confidence scale."""
    _same_events(_events(runs(name).traj), _events(original[0]))


def test_a_truncated_person_is_skipped_and_named(frames: list, tmp_path: Path) -> None:
    folder = rv.write_frames(rv.truncate_person(frames, index=100, values=40), tmp_path)
    with pytest.warns(UserWarning, match=r"000000000100_keypoints\.json.*40 values"):
        raw = kp.read_openpose(folder, fps=30.0)
    assert [s for s in raw.skipped if "000000000100" in s] == [
        "variant_000000000100_keypoints.json"]


def test_swapped_labels_swap_the_legs_only(runs, original) -> None:
    _same_events(_events(runs("swap_lr").traj), _events(original[0]), swap_legs=True)


def test_time_reversed_uses_the_former_backward_walk(frames: list, runs) -> None:
    """Reversed, the backward walk (195–343) is walked forward (heel first, toe last) and the
    forward walk backward: the stances used must all come from the former, which the meta
    lists as 9 contacts (5 L, 4 R) by hand: each stance used must be one of them, i.e. overlap
    its leg's listed contact by more than half of both (the first one, out of the standing
    pause, ends 9 frames before the listed onset there)."""
    traj = runs("time_reversed").traj
    last = len(frames) - 1
    found = sorted((leg, last - to, last - hs) for leg, hs, to in _events(traj))
    meta = {"L": [(204, 217), (231, 247), (266, 278), (290, 310), (321, 342)],
            "R": [(211, 226), (243, 256), (275, 285), (306, 325)]}
    assert all(195 <= hs and to <= 343 for _, hs, to in found), found
    for leg, hs, to in found:
        overlap = max(min(to, b) - max(hs, a) for a, b in meta[leg])
        match = next(c for c in meta[leg] if min(to, c[1]) - max(hs, c[0]) == overlap)
        assert overlap > 0.5 * max(to - hs, match[1] - match[0]), (leg, hs, to, match)
    assert len(found) >= 7, found
    assert {r["kind"] for r in traj.info.excluded_stances} >= {"backward"}


def test_backward_only_is_refused_with_a_reason(frames: list, tmp_path: Path) -> None:
    with pytest.raises(kp.KeypointsError, match="walking forward.*backward"):
        _ = _run(rv.crop(frames, first=190, last=350), tmp_path).traj


def test_forward_crop_keeps_the_stances(runs, original) -> None:
    """Only frames 30–160: the same five stances, each event within 2 frames (the crop ends
    move the ground line and the contact thresholds fitted to the walk)."""
    found, expected = _events(runs("crop_forward").traj), _events(original[0])
    assert len(found) == len(expected)
    for (leg, hs, to), (leg0, hs0, to0) in zip(found, expected, strict=True):
        assert leg == leg0 and abs(hs - hs0) <= 2 and abs(to - to0) <= 2


def test_generator_transformations_are_exact(frames: list) -> None:
    """Round trips of the generator itself: mirror twice, swap twice, scale and back."""
    def pose(fs: list) -> np.ndarray:
        return np.array([p["pose_keypoints_2d"] for _, d in fs[100:110] for p in d["people"]])
    assert np.allclose(pose(rv.mirror(rv.mirror(frames, width_px=640.0), width_px=640.0)),
                       pose(frames))
    assert np.array_equal(pose(rv.swap_legs(rv.swap_legs(frames))), pose(frames))
    assert np.allclose(pose(rv.scale(rv.scale(frames, factor=2.0), factor=0.5)), pose(frames))
    assert len(rv.drop_random(frames, fraction=0.25, seed=0)) == len(frames) - 100


def test_a_second_pass_is_named_when_left_out(frames: list, runs, original,
                                             tmp_path: Path) -> None:
    """The clip played twice: one run uses one walk (the first pass: the same five stances)
    and warns of the other, naming its frames; the original and the bystander warn of none."""
    folder = rv.write_frames(rv.concatenate(frames, times=2), tmp_path / "twice")
    raw = kp.read_openpose(folder, fps=30.0)
    with pytest.warns(UserWarning, match=r"1 other walk\(s\) at other times left out \(frames "
                      r"4\d\d–7\d\d"):
        tracks = kp.track_walker(raw, kp.CleanParams())
    _same_events(_events(kp.extract_trajectories(tracks)), _events(original[0]))
    for name in ("original", "bystander"):
        assert not [w for w in runs(name).warned if "other walk" in w], name


def test_other_walks_on_a_generated_walk(tmp_path: Path) -> None:
    """Without the real clip: a generated walk, 3 s of empty frames (beyond the 2 s fragment
    gap), the walk again. The second pass is named (its frames), the first used alone; one
    pass alone names none."""
    spec = case("human_foot", 0)
    walk = rv.read_frames(ks.write_openpose(ks.generate(spec), tmp_path / "walk"))
    gap = [(0, {"version": 1.3, "people": []})] * round(3.0 * spec.fps)
    twice = rv.renumber(walk + gap + walk)
    raw = kp.read_openpose(rv.write_frames(twice, tmp_path / "twice"), fps=spec.fps)
    second = len(walk) + len(gap)
    with pytest.warns(UserWarning, match=rf"1 other walk\(s\) at other times left out "
                      rf"\(frames {second}–"):
        tracks = kp.track_walker(raw, kp.CleanParams())
    assert tracks.frame[-1] < second
    raw = kp.read_openpose(tmp_path / "walk", fps=spec.fps)
    with warnings.catch_warnings():
        warnings.filterwarnings("error", message=".*other walk")
        kp.track_walker(raw, kp.CleanParams())


def _overlaps(rows: list[tuple[int, int]], first: float, last: float) -> bool:
    return any(a <= last and first <= b for a, b in rows)


@pytest.mark.parametrize(("name", "per_frame"), [("fps15", 0.5), ("dup_from15", 1.0),
                                                 ("claim25", 1.0), ("drop10", 1.0),
                                                 ("drop25", 1.0)])
def test_no_stance_is_lost_silently(name: str, per_frame: float, runs, original) -> None:
    """Each of the original's stances, at its frames in the variant (×0.5 every other frame),
    is used or named in ``excluded_stances`` (at 15 fps the first left stance is planted in
    too few samples for ``min_stance_s``: reported ``short``)."""
    info = runs(name).traj.info
    rows = [(e["heel_strike_frame"], e["toe_off_frame"]) for e in info.stance_events]
    rows += [(r["first_frame"], r["last_frame"]) for r in info.excluded_stances]
    for _, hs, to in _events(original[0]):
        assert _overlaps(rows, per_frame * hs, per_frame * to), (hs, to, rows)


#: Measured (`bench_real_variants.py`): at 15 fps the first left stance was lost and the first
#: right one contaminated (the foot +149 mm long), a doubled 15 fps source gave a foot −95 mm
#: short, until the running medians of the footfalls' positions and speeds stopped reaching
#: ±1/15 s at 15 fps (`median_half_width` 0 there: a heel strike 0.13 s before counted as
#: motion, the stances' first and last samples were lost) and the repeats left a 15 fps grid
#: (`RawFrames.frame_step` over the frames with a person: the same samples as fps15): now
#: both −9 mm long, −6 mm high, the same stances. The 25 / 24 fps claims
#: and the 10 % dropped files were +120 / +87 / +153 mm until the legs' rolling lines had to
#: confirm each other (`leg_floors.rolling_confirmed`). A quarter of the files lost (drop25)
#: kept 3 of the 5 stances and gave a 223 mm foot until a short hole next to an event stopped
#: making a stance incomplete (`footfalls._swing_seen`): now 5 stances, 225 / 101 mm.
@pytest.mark.parametrize("name", ["claim25", "claim24", "drop10", "drop25", "fps15",
                                  "dup_from15"])
def test_timing_variants_keep_stances_and_foot(name: str, runs, original) -> None:
    """Another frame rate, or files lost: the same stance count and the foot within one SD of
    the original's bootstrap (its length: heel and toe SDs in quadrature; its height: the
    heel's)."""
    traj0, check0 = original
    run = runs(name)
    assert len(run.traj.stances) == len(traj0.stances)
    check = run.foot()
    assert abs(check.foot_length_m - check0.foot_length_m) <= math.hypot(HEEL_SD_M, TOE_SD_M)
    assert abs(check.ankle_height_m - check0.ankle_height_m) <= HEEL_SD_M


def test_a_quarter_of_the_files_lost_keeps_the_legs(frames: list, original,
                                                    tmp_path: Path) -> None:
    """Seed 3 of a quarter of the files lost (issue 9): every stance used is on the leg of
    the original's stance it overlaps, each event within 2 frames of it (a lost file next to
    an event). It put 63–75 and 76–91 both on R (a stance split in two at a crossing counted
    as two steps of the alternation, `test_kp_label_holes`), a 345 mm foot. The original's
    other stances are named in ``excluded_stances`` (holes at their events; the split stance
    as two short pieces)."""
    info = _run(rv.drop_random(frames, fraction=0.25, seed=3), tmp_path).traj.info
    found = [(e["leg"], e["heel_strike_frame"], e["toe_off_frame"]) for e in info.stance_events]
    expected = _events(original[0])
    assert len(found) >= 2, found
    for leg, hs, to in found:
        match = max(expected, key=lambda o: min(to, o[2]) - max(hs, o[1]))
        assert leg == match[0] and abs(hs - match[1]) <= 2 and abs(to - match[2]) <= 2, found
    rows = [(hs, to) for _, hs, to in found]
    rows += [(r["first_frame"], r["last_frame"]) for r in info.excluded_stances]
    for _, hs, to in expected:
        assert _overlaps(rows, hs, to), (hs, to, rows)
