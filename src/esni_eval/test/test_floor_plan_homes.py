"""
The real homes drawn as floor-plan pictures and loaded back: the same walls, as good a home.

Each HouseExpo home is drawn as a PNG (white = free) at 5 and at 3 px per cell, with a white
margin, and loaded at that scale. Its walls must agree with the original's cell for cell,
and the joint segmentation of the loaded walls with the original objects must score as well
against the original truth as the original home does. The loaded home's own objects are
sampled on typed rooms: they must hold what the paper's commands ask for.
"""

from dataclasses import replace
import functools

from esni_core.agent_view import full_view
from esni_core.home_io import load_floor_plan, load_home, PlanScale
from esni_core.homes import builtin_homes_dir
from esni_core.knowledge import load_knowledge_base
from esni_core.typed_rooms import typed_sections
from esni_segmentation.scoring import score
from esni_segmentation.segmentation import segment
import numpy as np
from PIL import Image
import pytest

KB = load_knowledge_base()
REAL_HOMES = sorted(builtin_homes_dir().glob('real/he_*.yaml'))
MARGIN = 7                      # [px] of white around the drawing
COMMAND_OBJECTS = ('banana', 'cup', 'computer', 'book', 'cloth', 'toothbrush')


def draw(walls: np.ndarray, pixels_per_cell: int, path) -> None:
    """Write ``walls`` (map order) as a picture: black walls, white free cells and margin."""
    image = np.kron(np.flipud(~walls).astype(np.uint8) * 255,
                    np.ones((pixels_per_cell, pixels_per_cell), dtype=np.uint8))
    Image.fromarray(np.pad(image, MARGIN, constant_values=255)).save(path)


@functools.lru_cache(maxsize=None)
def original(path):
    """Return the home and the score of its joint segmentation against its own truth."""
    home = load_home(path, KB)
    return home, joint_score(home, home)


def joint_score(home, truth):
    occupancy, objects = full_view(home, KB)
    return score(segment('joint', occupancy, objects, KB, resolution=home.resolution), truth,
                 KB)


@pytest.mark.parametrize('pixels_per_cell', [5, 3])
@pytest.mark.parametrize('path', REAL_HOMES, ids=lambda path: path.stem)
def test_real_home_as_a_picture_is_as_good_as_the_original(tmp_path, path, pixels_per_cell):
    home, expected = original(path)
    draw(home.walls, pixels_per_cell, tmp_path / 'plan.png')
    plan = load_floor_plan(tmp_path / 'plan.png', KB, scale=PlanScale(
        home.resolution, pixels_per_metre=pixels_per_cell / home.resolution))
    assert plan.shape == home.shape
    agreement = float(np.mean(plan.walls == home.walls))
    assert agreement >= 0.99, f'{home.name}: walls agree on {100 * agreement:.1f} % of cells'
    # The picture's home has sampled objects: segment its walls with the original ones.
    quality = joint_score(replace(plan, objects=home.objects), home)
    assert quality.accuracy >= expected.accuracy - 0.01
    assert quality.sections_recognised >= expected.sections_recognised
    typed = typed_sections(~plan.walls, KB, plan.resolution)
    present = {KB.section_names[index] for index in np.unique(typed) if index >= 0}
    placed = {obj.name for obj in plan.objects}
    for name in COMMAND_OBJECTS:
        if present & set(KB.objects[name].sections):
            assert name in placed, f'{home.name}: no {name} although it has {sorted(present)}'
