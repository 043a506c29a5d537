"""One synthetic drive put together: road, trajectory, camera, network response and nuisances.

:class:`Simulator` turns a time into the frame's vehicle state, the K = 4 probability maps, the
ground truth and, on request, a camera-like RGB image. Frames are independent of each other
(the randomness is keyed by seed and frame index), so any frame can be rendered on its own.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import DTypeLike, NDArray

from pyroneld.camera import CameraModel
from pyroneld.synth.nuisances import (
    FalseLine,
    NoiseBank,
    Nuisances,
    false_line_map,
    false_lines,
    frame_rng,
    marking_missed,
    noise_field,
    occluder_box,
    ridge_gain,
    spurious_blobs,
    uses_noise_bank,
)
from pyroneld.synth.render import MapEffects, MapRenderer, Ridge
from pyroneld.synth.rgb import RgbRenderer
from pyroneld.synth.road import Road
from pyroneld.synth.scene import (
    DEFAULT_MAX_DISTANCE_M,
    GT_TOP_MARGIN_ROWS,
    ProjectedMarking,
    map_markings,
    project_markings,
)
from pyroneld.synth.truth import FrameTruth, frame_truth
from pyroneld.synth.vehicle import Trajectory, VehicleState
from pyroneld.vehicle import VehicleParams

# Opacity of false lines (old markings, arrows, seams) in the RGB image.
FALSE_LINE_OPACITY = 0.35
# Noise starts this many rows above the horizon (the network's response blurs that far).
SKY_MARGIN_ROWS = 2


@dataclass(frozen=True)
class SynthFrame:
    """One rendered frame: maps (K, H, W), its ground truth and optionally the RGB image."""

    maps: NDArray[np.generic]
    truth: FrameTruth
    rgb: NDArray[np.uint8] | None = None


@dataclass
class Simulator:
    """Renders the frames of one drive.

    Parameters
    ----------
    trajectory
        The road and how the vehicle drives along it.
    renderer
        The map renderer (camera, map size, network response).
    nuisances
        Knobs for the nuisances (all off by default).
    seed
        Seed of every random choice.
    vehicle
        Vehicle dimensions.
    max_distance
        Farthest road distance drawn in the maps (m).
    night
        Draw the RGB image at night.
    """

    trajectory: Trajectory
    renderer: MapRenderer
    nuisances: Nuisances = field(default_factory=Nuisances)
    seed: int = 0
    vehicle: VehicleParams = field(default_factory=VehicleParams)
    max_distance: float = DEFAULT_MAX_DISTANCE_M
    night: bool = False
    duration: float = 0.0
    _false: list[FalseLine] = field(init=False, repr=False)
    _lane0: int = field(init=False, repr=False)
    _rgb: RgbRenderer | None = field(init=False, repr=False, default=None)
    _noise: NoiseBank | None = field(init=False, repr=False, default=None)

    def __post_init__(self) -> None:
        road = self.trajectory.road
        s_from = self.trajectory.s0
        s_to = self.trajectory.s0 + self.trajectory.speed * self.duration + self.max_distance
        self._false = false_lines(road, self.nuisances, self.seed, s_from, s_to)
        self._lane0 = road.lane_of(self.trajectory.profile.offset(0.0))

    # ------------------------------------------------------------------ accessors
    @property
    def road(self) -> Road:
        return self.trajectory.road

    @property
    def camera(self) -> CameraModel:
        """The camera at its own resolution."""
        return self.renderer.camera

    @property
    def map_camera(self) -> CameraModel:
        """The camera at map resolution."""
        return self.renderer.map_camera

    @property
    def annotate_to_m(self) -> float:
        """How far ahead ground-truth lanes are annotated (m): GT_TOP_MARGIN_ROWS camera rows
        below the horizon, as in the CULane sample."""
        cam = self.camera
        x, _ = cam.image_to_ground(cam.cx, cam.horizon_row() + GT_TOP_MARGIN_ROWS)
        return float(x)

    def state(self, t: float) -> VehicleState:
        return self.trajectory.state(t)

    # ------------------------------------------------------------------ frames
    def project(self, state: VehicleState) -> list[ProjectedMarking]:
        """The road's markings projected into the camera image for ``state``."""
        return project_markings(
            self.road, state, self.camera, self.road.markings(), self.max_distance
        )

    def truth(self, index: int, t: float) -> FrameTruth:
        state = self.state(t)
        projected = self.project(state)
        lane = self.road.lane_of(state.d)
        return frame_truth(
            index,
            self.road,
            state,
            self.vehicle,
            projected,
            self.annotate_to_m,
            self.camera.height,
            map_markings(self.road, lane),
        )

    def frame(
        self, index: int, t: float, dtype: DTypeLike = np.uint8, rgb: bool = False
    ) -> SynthFrame:
        """Render frame ``index`` at time ``t`` (s)."""
        state = self.state(t)
        lane = self.road.lane_of(state.d)
        projected, false = self._project_scene(state, lane)
        assignment = map_markings(self.road, lane)
        truth = frame_truth(
            index,
            self.road,
            state,
            self.vehicle,
            projected,
            self.annotate_to_m,
            self.camera.height,
            assignment,
        )
        maps = self._maps(index, t, state, projected, false, assignment, dtype)
        image = self._rgb_image(t, state, projected, false) if rgb else None
        return SynthFrame(maps=maps, truth=truth, rgb=image)

    def maps(self, index: int, t: float, dtype: DTypeLike = np.uint8) -> NDArray[np.generic]:
        """Only the maps of frame ``index`` (skips the ground truth's polylines)."""
        state = self.state(t)
        lane = self.road.lane_of(state.d)
        projected, false = self._project_scene(state, lane)
        return self._maps(index, t, state, projected, false, map_markings(self.road, lane), dtype)

    def _maps(
        self,
        index: int,
        t: float,
        state: VehicleState,
        projected: list[ProjectedMarking],
        false: list[tuple[int, ProjectedMarking, float]],
        assignment: tuple[int | None, int | None, int | None, int | None],
        dtype: DTypeLike,
    ) -> NDArray[np.generic]:
        rend = self.renderer
        knobs = self.nuisances
        sx, sy = rend.scale
        rng = frame_rng(self.seed, index)
        ridges: list[Ridge] = []
        for k, j in enumerate(assignment):
            if j is None:
                continue
            pm = projected[j]
            rows = pm.rows(sx, sy, rend.crop_row, rend.height)
            gain = ridge_gain(knobs, rows, pm.style, j, self.seed, rng)
            if marking_missed(knobs, j, t):
                gain = knobs.miss_gain * gain
            ridges.append(Ridge(k, rows, gain=gain, style=pm.style))
        for target, p, false_gain in false:
            rows = p.rows(sx, sy, rend.crop_row, rend.height)
            ridges.append(Ridge(target, rows, gain=false_gain))
        boxes = []
        for occ in knobs.occluders:
            hit = occluder_box(occ, t, self.road, state, self._lane0, rend.map_camera)
            if hit is not None:
                boxes.append(hit[0])
        horizon = rend.map_camera.horizon_row()
        first_row = max(horizon, float(rend.crop_row))
        blobs = spurious_blobs(knobs, rng, rend.width, first_row, rend.height, rend.sigma_px)
        noise_row = max(int(np.floor(horizon)) - SKY_MARGIN_ROWS, rend.crop_row)
        noise = self._noise_window(rng, rend.width, rend.height - noise_row)
        effects = MapEffects(
            boxes=tuple(boxes),
            blobs=tuple(blobs),
            blur_sigma=knobs.blur_sigma,
            noise=noise,
            noise_first_row=noise_row,
        )
        return rend.render(ridges, effects, dtype)

    def _noise_window(
        self, rng: np.random.Generator, width: int, rows: int
    ) -> NDArray[np.float32] | None:
        """This frame's additive noise: drawn fresh, or for fine cells a window of the drive's
        noise bank (nuisances.uses_noise_bank); None when the knob is off."""
        if self.nuisances.pixel_noise <= 0.0 or rows <= 0:
            return None
        if not uses_noise_bank(self.nuisances, width, rows):
            return noise_field(self.nuisances, rng, width, rows)
        bank = self._noise
        if bank is None or (bank.width, bank.rows) != (width, rows):
            bank = self._noise = NoiseBank(self.nuisances, self.seed, width, rows)
        return bank.window(rng)

    def _project_scene(
        self, state: VehicleState, lane: int
    ) -> tuple[list[ProjectedMarking], list[tuple[int, ProjectedMarking, float]]]:
        """The road's markings (as :meth:`project`) and the false lines in view (the map each
        falls into, its projection, its gain), projected together in one call."""
        markings = self.road.markings()
        active = [
            fl
            for fl in self._false
            if fl.marking.s_end >= state.s and fl.marking.s_start <= state.s + self.max_distance
        ]
        every = list(markings) + [fl.marking for fl in active]
        proj = project_markings(self.road, state, self.camera, every, self.max_distance)
        by_marking = {id(p.marking): p for p in proj}
        projected = [by_marking[id(mk)] for mk in markings if id(mk) in by_marking]
        false = []
        for fl in active:
            p = by_marking.get(id(fl.marking))
            target = false_line_map(self.road, state, lane, fl)
            if p is not None and target is not None:
                false.append((target, p, fl.gain))
        return projected, false

    def _rgb_image(
        self,
        t: float,
        state: VehicleState,
        projected: list[ProjectedMarking],
        false: list[tuple[int, ProjectedMarking, float]],
    ) -> NDArray[np.uint8]:
        if self._rgb is None:
            self._rgb = RgbRenderer(self.camera, night=self.night, seed=self.seed)
        corners = []
        for occ in self.nuisances.occluders:
            hit = occluder_box(occ, t, self.road, state, self._lane0, self.camera)
            if hit is not None:
                corners.append(hit[1])
        faint = [(p, FALSE_LINE_OPACITY) for _, p, _ in false]
        return self._rgb.render(self.road, state, projected, occluders=corners, faint=faint)
