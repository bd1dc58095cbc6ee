"""
Score a segmentation against a home's ground truth: accuracy, IoU, sections recognised.

Measures, over the **evaluated cells** = free cells (not wall, not furniture) that carry a
ground-truth section (cells marked ``.``, like the house corridor, are left out):

- **accuracy**: the fraction of evaluated cells whose predicted section kind equals the
  ground truth. ``bedroom_2`` counts as ``bedroom``; a cell without a prediction (unknown to
  the agent, or unlabelled) counts as **wrong**.
- **iou**, per section kind k of the truth or the prediction:
  ``|pred = k ∧ truth = k| / |pred = k ∨ truth = k|`` over the evaluated cells (a kind the
  home does not have, when predicted, has IoU 0).
- **sections_recognised**: the number of ground-truth kinds with IoU >= ``iou_threshold``
  (0.5 by default: most of the section is found and most of what is called k is k).

Pure (no simulator, no explorer): the segmentation's own tests, ``esni_eval`` and the demo
all score with it.
"""

from dataclasses import dataclass
from typing import Any

from esni_core.knowledge import KnowledgeBase
from esni_segmentation.segmentation import kind, Segmentation
import numpy as np

IOU_THRESHOLD = 0.5


@dataclass
class Score:
    """How well a segmentation matches the ground truth (see the module docstring)."""

    accuracy: float
    iou: dict[str, float]
    sections_recognised: int
    recognised: list[str]       # the ground-truth kinds counted in sections_recognised
    sections_truth: int         # distinct ground-truth kinds (on evaluated cells)
    truth: list[str]            # those kinds
    predicted: list[str]        # predicted section names (bedroom, bedroom_2, …)
    evaluated_cells: int
    unlabelled_cells: int       # evaluated cells without a prediction (counted wrong)


def evaluated_mask(home: Any, knowledge_base: KnowledgeBase) -> np.ndarray:
    """Return the evaluated cells: free (not wall, not furniture) with a ground-truth section."""
    immovable = {name for name, info in knowledge_base.objects.items() if not info.movable}
    return ~home.blocked(immovable) & (home.sections >= 0)


def score(segmentation: Segmentation, home: Any, knowledge_base: KnowledgeBase,
          iou_threshold: float = IOU_THRESHOLD) -> Score:
    """
    Score ``segmentation`` against ``home``'s ground-truth sections.

    :raises ValueError: if the shapes differ.
    """
    if segmentation.labels.shape != home.shape:
        raise ValueError(f'segmentation is {segmentation.labels.shape[1]}x'
                         f'{segmentation.labels.shape[0]} but home {home.name} is '
                         f'{home.width}x{home.height}')
    mask = evaluated_mask(home, knowledge_base)
    truth_kinds = {kind(name) for name in home.section_names}
    kinds = sorted(truth_kinds | {kind(name) for name in segmentation.names},
                   key=lambda k: _order(k, knowledge_base))
    truth_names = np.array(home.section_names + [''], dtype=object)
    predicted_names = np.array([kind(n) for n in segmentation.names] + [''], dtype=object)
    truth = truth_names[home.sections[mask]]
    predicted = predicted_names[segmentation.labels[mask]]
    cells = int(mask.sum())
    accuracy = float(np.mean(predicted == truth)) if cells else 0.0
    iou = {}
    for section in kinds:
        union = int(np.sum((predicted == section) | (truth == section)))
        if union:
            iou[section] = float(np.sum((predicted == section) & (truth == section)) / union)
    truth_present = [k for k in kinds if k in truth_kinds and np.any(truth == k)]
    recognised = [k for k in truth_present if iou[k] >= iou_threshold]
    return Score(accuracy, iou, len(recognised), recognised, len(truth_present),
                 truth_present, list(segmentation.names), cells,
                 int(np.sum(segmentation.labels[mask] < 0)))


def _order(section: str, knowledge_base: KnowledgeBase) -> tuple[int, str]:
    names = knowledge_base.section_names
    return (names.index(section) if section in names else len(names), section)
