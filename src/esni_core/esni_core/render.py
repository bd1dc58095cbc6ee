"""
Pictures of a home as the robot knows it: occupancy, sections, objects, robot and paths.

Pure drawing with matplotlib's Agg backend (no display, no rclpy). The grids are drawn as
one image (``imshow``), never as one patch per cell, so a 400 x 400 map draws as fast as a
40 x 40 one. Cells are ``(x, y)`` and arrays ``[y, x]`` with row 0 at the bottom, as in
``nav_msgs/OccupancyGrid``; cell ``(x, y)`` covers the square ``[x, x + 1] x [y, y + 1]`` of
the axes.
"""

import colorsys
from dataclasses import dataclass
import os
import re
from typing import Iterable, Optional, Sequence
import zlib

from matplotlib import colors, patheffects
# The Agg canvas directly, not pyplot: no display, no global figure state, no backend switch.
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
import numpy as np

Cell = tuple[int, int]

# Size of every picture [px]: fixed, so pictures of one run line up and tests can check it.
FIGURE_SIZE_PX = (1200, 900)
DPI = 100

UNKNOWN_COLOUR = (0.74, 0.74, 0.76)
FREE_COLOUR = (0.98, 0.98, 0.97)
WALL_COLOUR = (0.16, 0.17, 0.20)
FURNITURE_CELL_COLOUR = (0.62, 0.52, 0.44)  # an occupied cell holding furniture

# One colour per section kind (light enough for the markers drawn over it).
SECTION_PALETTE = {
    'kitchen': '#f4a259',
    'living_room': '#f2d16b',
    'bedroom': '#7fb8e6',
    'studio': '#9ed47f',
    'bathroom': '#c6a7e0',
    'balcony': '#f29bbf',
}
# Kinds not in the palette get one of these, chosen by a hash of the name (stable across runs).
EXTRA_PALETTE = ('#8fd9d2', '#e0b48a', '#b8c4d6', '#d9e38a', '#e8a3a3', '#a3e8b8')
# Lightness changes for the second, third, ... section of one kind (bedroom_2, bedroom_3).
_SHADE_STEPS = (0.0, -0.13, 0.10, -0.24, 0.18, -0.32)

MOVABLE_COLOUR = '#d62828'
FURNITURE_COLOUR = '#6b4226'
BOUNDARY_COLOUR = '#222222'
ROBOT_COLOUR = '#0b3d91'
PLAN_COLOUR = '#0096c7'
TRAJECTORY_COLOUR = '#7b2cbf'
START_COLOUR = '#2a9d3f'
CLOSED_DOOR_COLOUR = '#e4572e'  # a doorway that is shut: a wall until it opens

# Above this many objects their names are not written.
MAX_NAMED_OBJECTS = 150

_INSTANCE = re.compile(r'^(.*?)_(\d+)$')


def section_kind(name: str) -> tuple[str, int]:
    """Return the kind of a section name and its instance number (``bedroom_2`` -> 2)."""
    match = _INSTANCE.match(name)
    if match and match.group(1):
        return match.group(1), max(1, int(match.group(2)))
    return name, 1


def section_colour(name: str) -> tuple[float, float, float]:
    """
    Return the RGB colour (0..1) of a section.

    Sections of one kind share a hue: ``bedroom_2`` is a darker shade of ``bedroom``.
    """
    kind, instance = section_kind(name)
    base = SECTION_PALETTE.get(kind)
    if base is None:
        base = EXTRA_PALETTE[zlib.crc32(kind.encode()) % len(EXTRA_PALETTE)]
    rgb = colors.to_rgb(base)
    step = _SHADE_STEPS[(instance - 1) % len(_SHADE_STEPS)]
    if step == 0.0:
        return rgb
    hue, lightness, saturation = colorsys.rgb_to_hls(*rgb)
    lightness = min(0.95, max(0.15, lightness + step))
    return colorsys.hls_to_rgb(hue, lightness, saturation)


def section_label(name: str) -> str:
    """Return a section name for people: ``living_room`` -> ``living room``."""
    return name.replace('_', ' ')


@dataclass(frozen=True)
class RenderResult:
    """
    What ``render_scene`` wrote: the file, its size and where the grid lies in it.

    ``grid_px`` is ``(left, bottom, right, top)`` of the grid's outer edges in image pixels,
    measured from the image's top-left corner (so ``bottom > top``).
    """

    path: str
    width_px: int
    height_px: int
    grid_shape: tuple[int, int]
    grid_px: tuple[float, float, float, float]

    def cell_pixel(self, cell: Cell) -> tuple[int, int]:
        """Return the ``(column, row)`` image pixel at the centre of a grid cell."""
        height, width = self.grid_shape
        left, bottom, right, top = self.grid_px
        column = left + (cell[0] + 0.5) / width * (right - left)
        row = bottom + (cell[1] + 0.5) / height * (top - bottom)
        return int(round(column)), int(round(row))


# The kinds of cell every picture of a map tells apart (this renderer, the web page), one
# rule for both: a free cell of section i is SECTION_CELL + i.
UNKNOWN_CELL, FREE_CELL, WALL_CELL, FURNITURE_CELL, CLOSED_DOOR_CELL = range(5)
SECTION_CELL = 16


def cell_kinds(occupancy: np.ndarray, labels: Optional[np.ndarray] = None,
               furniture: Iterable[Cell] = (), closed_doors: Iterable[Cell] = ()) -> np.ndarray:
    """
    Return the kind of each cell of a map, ``[H, W]`` int32 (the ``*_CELL`` constants).

    :param occupancy: int8 -1 unknown / 0 free / 100 occupied, indexed ``[y, x]``.
    :param labels: int16 section index per cell (-1 none), same shape, or None.
    :param furniture: occupied cells holding furniture (drawn lighter than walls).
    :param closed_doors: cells of doorways that are shut now (drawn over everything).
    :raises ValueError: if the arrays are not 2-D of one shape.
    """
    occupancy = np.asarray(occupancy)
    if occupancy.ndim != 2:
        raise ValueError(f'occupancy must be a 2-D array, got shape {occupancy.shape}')
    kinds = np.full(occupancy.shape, UNKNOWN_CELL, dtype=np.int32)
    kinds[occupancy == 0] = FREE_CELL
    kinds[occupancy > 0] = WALL_CELL
    height, width = occupancy.shape
    for x, y in furniture:
        if 0 <= x < width and 0 <= y < height and occupancy[y, x] > 0:
            kinds[y, x] = FURNITURE_CELL
    if labels is not None:
        labels = np.asarray(labels)
        if labels.shape != occupancy.shape:
            raise ValueError(f'labels shape {labels.shape} differs from the map shape '
                             f'{occupancy.shape}')
        # A section colours a cell the robot may stand on: free, or not yet known as occupied.
        sectioned = (labels >= 0) & (occupancy <= 0)
        kinds[sectioned] = SECTION_CELL + labels[sectioned]
    for x, y in closed_doors:
        if 0 <= x < width and 0 <= y < height:
            kinds[int(y), int(x)] = CLOSED_DOOR_CELL
    return kinds


def scene_image(occupancy: np.ndarray, labels: Optional[np.ndarray] = None,
                section_names: Sequence[str] = (),
                furniture: Iterable[Cell] = (),
                closed_doors: Iterable[Cell] = ()) -> np.ndarray:
    """
    Return the ``[H, W, 3]`` RGB image (0..1) of an occupancy grid with sections coloured.

    The cells as ``cell_kinds`` tells them apart, each kind in its colour.

    :param section_names: names of the section indices.
    :raises ValueError: if the shapes differ or a label has no name.
    """
    kinds = cell_kinds(occupancy, labels, furniture, closed_doors)
    if labels is not None and np.size(labels) and np.max(labels) >= len(section_names):
        raise ValueError(f'label {int(np.max(labels))} has no section name (names: '
                         f'{list(section_names)})')
    colours = np.empty((SECTION_CELL + len(section_names), 3), dtype=np.float32)
    colours[:] = FREE_COLOUR
    colours[UNKNOWN_CELL] = UNKNOWN_COLOUR
    colours[WALL_CELL] = WALL_COLOUR
    colours[FURNITURE_CELL] = FURNITURE_CELL_COLOUR
    colours[CLOSED_DOOR_CELL] = colors.to_rgb(CLOSED_DOOR_COLOUR)
    for index, name in enumerate(section_names):
        colours[SECTION_CELL + index] = section_colour(name)
    return colours[kinds]


def render_scene(path: str, occupancy: np.ndarray, labels: Optional[np.ndarray] = None,
                 section_names: Sequence[str] = (),
                 boundary_points: Optional[Iterable[Cell]] = None,
                 objects: Iterable[tuple] = (),
                 robot: Optional[Cell] = None, plan: Optional[Sequence[Cell]] = None,
                 trajectory: Optional[Sequence[Cell]] = None,
                 title: str = '', closed_doors: Iterable[Cell] = ()) -> RenderResult:
    """
    Draw a home map with its sections, boundary points, objects, robot and paths to a PNG.

    :param path: the PNG file to write (its directory is created).
    :param occupancy: int8 -1 unknown / 0 free / 100 occupied ``[H, W]``, row 0 at the bottom.
    :param labels: int16 section index per cell ``[H, W]`` (-1 none), or None.
    :param section_names: the name of each section index (``bedroom_2``: a bedroom shade).
    :param boundary_points: cells drawn as small dots (paper's boundary points).
    :param objects: ``(name, cell, movable)`` or ``(name, cell, movable, note)``; movable
        objects are round, furniture square. The note is written after the name (how long
        ago it was last seen); ``gone`` draws a hollow marker: not there any more.
    :param robot: the robot's cell.
    :param plan: the planned path (cells), drawn dashed with an arrow at its end.
    :param trajectory: cells the robot went through, drawn with start and end markers.
    :param title: the picture's title.
    :param closed_doors: the cells of doorways that are shut now, drawn over the map.
    :returns: the file written and where the grid lies in it.
    :raises ValueError: on arrays of the wrong shape.
    """
    occupancy = np.asarray(occupancy)
    objects = [tuple(obj) + ('',) * (4 - len(obj)) for obj in objects]
    closed = [(int(x), int(y)) for x, y in closed_doors]
    image = scene_image(occupancy, labels, section_names,
                        [cell for _, cell, movable, _ in objects if not movable], closed)
    height, width = occupancy.shape
    figure = Figure(figsize=(FIGURE_SIZE_PX[0] / DPI, FIGURE_SIZE_PX[1] / DPI), dpi=DPI)
    FigureCanvasAgg(figure)
    # The grid on the left, the legend in a column on the right.
    axes = figure.add_axes((0.04, 0.06, 0.70, 0.86))
    axes.imshow(image, origin='lower', extent=(0, width, 0, height),
                interpolation='nearest', aspect='equal')
    axes.set_xlim(0, width)
    axes.set_ylim(0, height)
    _style_axes(axes, width, height)
    figure.canvas.draw()  # fixes the axes box, so marker sizes can follow the cell size
    cell_pt = _cell_size_points(figure, axes, width, height)
    handles = _legend_for_sections(labels, section_names)
    handles += _draw_boundary(axes, boundary_points, cell_pt)
    handles += _draw_trajectory(axes, trajectory, cell_pt)
    handles += _draw_plan(axes, plan, cell_pt)
    handles += _draw_objects(axes, objects, cell_pt)
    handles += _draw_robot(axes, robot, cell_pt)
    if closed:
        handles.append(Patch(facecolor=CLOSED_DOOR_COLOUR, label='closed door'))
    handles += [Patch(facecolor=FREE_COLOUR, edgecolor='#999999', label='free, no section'),
                Patch(facecolor=WALL_COLOUR, label='wall'),
                Patch(facecolor=UNKNOWN_COLOUR, label='unknown')]
    figure.legend(handles=handles, loc='upper left', bbox_to_anchor=(0.76, 0.92),
                  frameon=False, fontsize=10, handlelength=1.6, borderaxespad=0.0)
    if title:
        figure.suptitle(title, x=0.04, y=0.975, ha='left', fontsize=13)
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    figure.savefig(path, dpi=DPI, format='png')
    (left, bottom), (right, top) = axes.transData.transform([(0, 0), (width, height)])
    figure_height = figure.bbox.height
    grid_px = (float(left), float(figure_height - bottom), float(right),
               float(figure_height - top))
    size = (int(round(figure.bbox.width)), int(round(figure_height)))
    return RenderResult(path=path, width_px=size[0], height_px=size[1],
                        grid_shape=(height, width), grid_px=grid_px)


def _style_axes(axes, width: int, height: int) -> None:
    """Put cell ticks on the axes, and a faint cell grid on small maps."""
    axes.tick_params(labelsize=8, length=2)
    step = max(1, int(np.ceil(max(width, height) / 10 / 5)) * 5)
    axes.set_xticks(np.arange(0, width + 1, step))
    axes.set_yticks(np.arange(0, height + 1, step))
    axes.set_xlabel('x [cells]', fontsize=9)
    axes.set_ylabel('y [cells]', fontsize=9)
    if max(width, height) <= 64:
        axes.set_xticks(np.arange(0, width + 1), minor=True)
        axes.set_yticks(np.arange(0, height + 1), minor=True)
        axes.tick_params(which='minor', length=0)
        axes.grid(which='minor', color='#000000', alpha=0.07, linewidth=0.5)
    for spine in axes.spines.values():
        spine.set_color('#555555')


def _cell_size_points(figure, axes, width: int, height: int) -> float:
    """Return the side of one cell in typographic points."""
    box = axes.get_window_extent()
    pixels = min(box.width / width, box.height / height)
    return pixels * 72.0 / figure.dpi


def _centres(cells: Iterable[Cell]) -> np.ndarray:
    """Return an (N, 2) float array of cell centres."""
    points = np.asarray([(c[0], c[1]) for c in cells], dtype=float).reshape(-1, 2)
    return points + 0.5


def _legend_for_sections(labels, section_names: Sequence[str]) -> list:
    """Return legend patches for the sections that label at least one cell, in name order."""
    if labels is None:
        return []
    present = set(np.unique(np.asarray(labels)).tolist())
    return [Patch(facecolor=section_colour(name), edgecolor='#666666',
                  label=section_label(name))
            for index, name in sorted(enumerate(section_names), key=lambda item: item[1])
            if index in present]


def _draw_boundary(axes, boundary_points, cell_pt: float) -> list:
    """Draw boundary points as small dots; return their legend entry."""
    if boundary_points is None:
        return []
    points = _centres(boundary_points)
    if not len(points):
        return []
    size = max(1.6, 0.28 * cell_pt) ** 2
    axes.scatter(points[:, 0], points[:, 1], s=size, c=BOUNDARY_COLOUR, marker='o',
                 linewidths=0, zorder=3)
    return [Line2D([], [], linestyle='none', marker='o', markersize=4, color=BOUNDARY_COLOUR,
                   label='boundary point')]


def _arrow_indices(count: int, arrows: int) -> list[int]:
    """Return the end indices of ``arrows`` segments spread along ``count`` points."""
    if count < 2:
        return []
    return sorted(set(np.linspace(1, count - 1, num=min(arrows, count - 1))
                      .round().astype(int).tolist()))


def _arrow(axes, start, end, colour, cell_pt: float, zorder: float) -> None:
    """Draw an arrowhead on the segment from ``start`` to ``end``."""
    if np.allclose(start, end):
        return
    head = max(6.0, 0.55 * cell_pt)
    axes.annotate('', xy=end, xytext=start, zorder=zorder,
                  arrowprops={'arrowstyle': f'-|>,head_length={head / 10:.2f},'
                                            f'head_width={head / 20:.2f}',
                              'color': colour, 'linewidth': 0, 'shrinkA': 0, 'shrinkB': 0})


def _draw_trajectory(axes, trajectory, cell_pt: float) -> list:
    """
    Draw the trajectory: a line shaded from light (early) to dark (late), with arrows.

    The start is a green dot, the end a square; the shading keeps a long run that crosses
    itself readable.
    """
    if not trajectory:
        return []
    points = _centres(trajectory)
    width = max(1.6, 0.22 * cell_pt)
    shades = _trajectory_colours(max(1, len(points) - 1))
    if len(points) > 1:
        segments = np.stack([points[:-1], points[1:]], axis=1)
        axes.add_collection(LineCollection(segments, colors=shades, linewidths=width,
                                           capstyle='round', joinstyle='round', zorder=4))
        for index in _arrow_indices(len(points), 8):
            _arrow(axes, points[index - 1], points[index], shades[index - 1], cell_pt, 4.1)
    marker = max(7.0, 0.75 * cell_pt)
    axes.plot(*points[0], marker='o', markersize=marker, color=START_COLOUR,
              markeredgecolor='white', markeredgewidth=1.0, zorder=4.2)
    axes.plot(*points[-1], marker='s', markersize=marker * 0.8, color=TRAJECTORY_COLOUR,
              markeredgecolor='white', markeredgewidth=1.0, zorder=4.2)
    return [Line2D([], [], color=TRAJECTORY_COLOUR, linewidth=2.5,
                   label='trajectory (light: early)'),
            Line2D([], [], linestyle='none', marker='o', markersize=7, color=START_COLOUR,
                   markeredgecolor='white', label='trajectory start'),
            Line2D([], [], linestyle='none', marker='s', markersize=6,
                   color=TRAJECTORY_COLOUR, markeredgecolor='white', label='trajectory end')]


def _trajectory_colours(count: int) -> np.ndarray:
    """Return ``count`` RGBA colours from a light to the full trajectory colour."""
    light = np.array(colors.to_rgba('#d7c3f0'))
    dark = np.array(colors.to_rgba(TRAJECTORY_COLOUR))
    weights = np.linspace(0.0, 1.0, count)[:, None] if count > 1 else np.ones((1, 1))
    return light + (dark - light) * weights


def _draw_plan(axes, plan, cell_pt: float) -> list:
    """Draw the planned path dashed, with arrows and an arrowhead on the goal."""
    if not plan:
        return []
    points = _centres(plan)
    width = max(1.5, 0.18 * cell_pt)
    axes.plot(points[:, 0], points[:, 1], color=PLAN_COLOUR, linewidth=width,
              linestyle=(0, (2.5, 1.5)), dash_capstyle='round', zorder=5)
    for index in _arrow_indices(len(points), 5):
        _arrow(axes, points[index - 1], points[index], PLAN_COLOUR, cell_pt, 5.1)
    axes.plot(*points[-1], marker='*', markersize=max(10.0, 1.1 * cell_pt), color=PLAN_COLOUR,
              markeredgecolor='white', markeredgewidth=0.8, zorder=5.2)
    return [Line2D([], [], color=PLAN_COLOUR, linewidth=2.0, linestyle='--',
                   label='planned path'),
            Line2D([], [], linestyle='none', marker='*', markersize=10, color=PLAN_COLOUR,
                   markeredgecolor='white', label='plan goal')]


def _draw_objects(axes, objects, cell_pt: float) -> list:
    """
    Draw movable objects as red dots, furniture as brown squares, each with its name.

    A note follows the name ("cup, 3 min ago"); a ``gone`` one is a hollow dot, "cup (gone)".
    A name goes to the first of four places around its marker where it overlaps no name
    drawn before and stays inside the map. Names are left out when there are more than
    ``MAX_NAMED_OBJECTS`` (they would hide the map).
    """
    objects = list(objects)
    if not objects:
        return []
    size = max(6.0, 0.62 * cell_pt)
    font = min(9.0, max(5.5, 0.55 * cell_pt))
    outline = [patheffects.withStroke(linewidth=2.2, foreground='white')]
    renderer = axes.figure.canvas.get_renderer()
    inside = axes.get_window_extent()
    placed = []
    offset = 0.5 * size + 1.0
    places = ((offset, offset, 'left', 'bottom'), (offset, -offset, 'left', 'top'),
              (-offset, offset, 'right', 'bottom'), (-offset, -offset, 'right', 'top'))
    for name, cell, movable, note in objects:
        x, y = cell[0] + 0.5, cell[1] + 0.5
        colour = MOVABLE_COLOUR if movable else FURNITURE_COLOUR
        gone = note == 'gone'
        axes.plot(x, y, marker='o' if movable else 's', markersize=size,
                  color='white' if gone else colour,
                  markeredgecolor=colour if gone else 'white',
                  markeredgewidth=1.6 if gone else 0.8, zorder=6)
        label = section_label(name) + (' (gone)' if gone else f', {note}' if note else '')
        if len(objects) > MAX_NAMED_OBJECTS:
            continue
        best = None
        for dx, dy, horizontal, vertical in places:
            text = axes.annotate(label, (x, y), xytext=(dx, dy),
                                 textcoords='offset points', fontsize=font, zorder=7,
                                 ha=horizontal, va=vertical, color='#111111',
                                 path_effects=outline)
            box = text.get_window_extent(renderer)
            overlap = sum(_overlap_area(box, other) for other in placed)
            outside = box.width * box.height - _overlap_area(box, inside)
            cost = overlap + 4 * outside
            if best is None or cost < best[0]:
                if best is not None:
                    best[1].remove()
                best = (cost, text, box)
            else:
                text.remove()
            if cost == 0:
                break
        placed.append(best[2])
    handles = []
    if any(movable for _, _, movable, _ in objects):
        handles.append(Line2D([], [], linestyle='none', marker='o', markersize=8,
                              color=MOVABLE_COLOUR, markeredgecolor='white',
                              label='movable object'))
    if any(note == 'gone' for *_, note in objects):
        handles.append(Line2D([], [], linestyle='none', marker='o', markersize=8,
                              color='white', markeredgecolor=MOVABLE_COLOUR,
                              markeredgewidth=1.6, label='not there any more'))
    if not all(movable for _, _, movable, _ in objects):
        handles.append(Line2D([], [], linestyle='none', marker='s', markersize=8,
                              color=FURNITURE_COLOUR, markeredgecolor='white',
                              label='furniture'))
    return handles


def _overlap_area(a, b) -> float:
    """Return the area shared by two display boxes."""
    width = min(a.x1, b.x1) - max(a.x0, b.x0)
    height = min(a.y1, b.y1) - max(a.y0, b.y0)
    return width * height if width > 0 and height > 0 else 0.0


def _draw_robot(axes, robot, cell_pt: float) -> list:
    """Draw the robot as a large ringed disc."""
    if robot is None:
        return []
    size = max(12.0, 1.25 * cell_pt)
    axes.plot(robot[0] + 0.5, robot[1] + 0.5, marker='o', markersize=size, color=ROBOT_COLOUR,
              markeredgecolor='#ffd60a', markeredgewidth=max(1.2, 0.12 * cell_pt), zorder=8)
    return [Line2D([], [], linestyle='none', marker='o', markersize=11, color=ROBOT_COLOUR,
                   markeredgecolor='#ffd60a', markeredgewidth=2, label='robot')]
