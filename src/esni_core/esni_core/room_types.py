"""
Name the rooms of a home jointly: the most probable section (or none) for every room at once.

A room's name is not decided by its own objects alone. A large room with an armchair and a
book next to a kitchen is the living room, not a second studio; a home rarely has two
kitchens; a narrow room that every other room opens onto is a hall. So every room ``r``
gets a cost ``-log P(section s | r)`` per section, from

- its objects: each object ``o`` adds ``log(w(o, s) + floor)``, with ``w`` the knowledge-base
  weight; a key object has weight 1 for its section and a far lower floor (it decides its
  room, as in the paper); movable objects count less, people carry them about; a room with
  no object pays ``empty_room`` for any section;
- its size: the area is log-normal per section (``rooms.sections.<s>.area_m2``);
- its place: ``hub`` when most other rooms open onto it, ``narrow`` when it is a corridor;

and the home pays for the number of rooms of each kind (``count``: one kitchen, one living
room, several bedrooms). The count costs are convex, so the best assignment of all rooms is
an assignment problem (rooms to the slots "first kitchen", "second kitchen", …), solved
exactly. Space with no section (corridors, halls, storage) is one more label, with its own
prior. Every prior is in the knowledge base's ``rooms`` block, with its source.

The confidence of a room is ``1 / (1 + exp(-Δ))``, with ``Δ`` how much more the best whole
home costs once that room may not have its label: the odds between the best naming and the
best one that names this room otherwise.

Pure: used by segmentation (rooms with their objects) and by the floor-plan loader (rooms of
a picture, with no objects yet).
"""

from dataclasses import dataclass
import math
from typing import Iterable, Sequence

from esni_core.knowledge import KnowledgeBase, RoomPrior
import numpy as np
from scipy.optimize import linear_sum_assignment

NO_SECTION = -1
_FORBIDDEN = 1e9       # the cost of an impossible slot (finite: the solver needs numbers)
_PAST_COUNT = 3.0      # extra nats per room beyond a count list, on top of its last ratio


@dataclass(frozen=True)
class Room:
    """What the naming knows of one room."""

    area_m2: float
    objects: tuple[str, ...] = ()    # object kind names of the known objects inside
    hub: bool = False                # most other rooms open onto it
    narrow: bool = False             # shaped like a corridor (see ``corridor_shaped``)


@dataclass(frozen=True)
class Naming:
    """The joint naming: a section index per room (NO_SECTION for none) and a confidence."""

    sections: list[int]       # index into knowledge_base.section_names, or NO_SECTION
    confidence: list[float]   # in [0.5, 1]: the odds of this label against the next best
    cost: float               # -log P of the whole naming (up to a constant)


def corridor_shaped(area_m2: float, radius_m: float, knowledge_base: KnowledgeBase) -> bool:
    """
    Return whether a room is shaped like a corridor: too narrow, or long for its width.

    :param radius_m: the radius of the largest circle that fits in the room.
    """
    priors = knowledge_base.room_priors
    return radius_m < priors.narrow_m or area_m2 > priors.corridor_ratio * (2 * radius_m) ** 2


def object_evidence(objects: Iterable[str], knowledge_base: KnowledgeBase) -> np.ndarray:
    """
    Return the log-likelihood of the objects per label: sections in file order, then none.

    Objects the knowledge base does not know say nothing.
    """
    priors = knowledge_base.room_priors
    sections = knowledge_base.section_names
    evidence = np.zeros(len(sections) + 1)
    for name in objects:
        info = knowledge_base.objects.get(name)
        if info is None:
            continue
        share = priors.movable if info.movable else 1.0
        weights = np.array([info.sections.get(section, 0.0) for section in sections])
        floor = priors.key_floor if info.key else priors.object_floor
        evidence[:-1] += share * np.log(weights + floor)
        evidence[-1] += share * math.log(priors.object_in_no_section)
    return evidence


def room_costs(rooms: Sequence[Room], knowledge_base: KnowledgeBase, *,
               objects_seen: bool = True) -> np.ndarray:
    """
    Return ``cost[room, label]`` = -log P(label | room) up to a constant, without counts.

    Labels are the sections in file order, then none (the last column).

    :param objects_seen: False for rooms whose objects nobody has looked for (a floor plan):
        then an empty room is not evidence against a section.
    """
    priors = knowledge_base.room_priors
    sections = knowledge_base.section_names
    label_priors = [priors.sections.get(name) for name in sections] + [priors.no_section]
    costs = np.zeros((len(rooms), len(sections) + 1))
    for row, room in enumerate(rooms):
        costs[row] -= object_evidence(room.objects, knowledge_base)
        for column, prior in enumerate(label_priors):
            if prior is not None:
                costs[row, column] -= _place_log_likelihood(room, prior)
        if objects_seen and not room.objects:
            costs[row, :-1] += priors.empty_room
    return costs


def _place_log_likelihood(room: Room, prior: RoomPrior) -> float:
    """Return log p(area) (log-normal) plus the hub and narrow log-odds of ``prior``."""
    z = (math.log(max(room.area_m2, 1e-3)) - math.log(prior.area_m2)) / prior.area_spread
    return (-math.log(prior.area_spread) - 0.5 * z * z + (prior.hub if room.hub else 0.0)
            + (prior.narrow if room.narrow else 0.0))


def count_costs(prior: RoomPrior, rooms: int) -> list[float]:
    """
    Return the cost of the 1st, 2nd, … room of a kind: ``-log P(n) / P(n - 1)``.

    Non-decreasing (a convex count cost), which keeps the assignment exact: ratios are
    made non-increasing, and rooms beyond the list cost ``_PAST_COUNT`` more each.
    """
    if not prior.count:
        return [0.0] * rooms
    costs, last = [], -math.inf
    for n in range(1, rooms + 1):
        if n < len(prior.count):
            before, here = prior.count[n - 1], prior.count[n]
            cost = _FORBIDDEN if here == 0 else (
                -_FORBIDDEN if before == 0 else -math.log(here / before))
        else:
            cost = last + _PAST_COUNT
        last = max(last, cost)
        costs.append(last)
    return costs


def name_rooms(rooms: Sequence[Room], knowledge_base: KnowledgeBase, *,
               objects_seen: bool = True) -> Naming:
    """
    Return the most probable section (or none) of every room, decided for the home at once.

    :param objects_seen: see ``room_costs``.
    """
    if not rooms:
        return Naming([], [], 0.0)
    costs = room_costs(rooms, knowledge_base, objects_seen=objects_seen)
    slots = _slots(costs, knowledge_base)
    labels, total = _solve(costs, slots)
    confidence = []
    for row, label in enumerate(labels):
        forced = costs.copy()
        forced[row, label] = _FORBIDDEN
        _, other = _solve(forced, slots)
        confidence.append(_odds(other - total))
    none = costs.shape[1] - 1
    return Naming([NO_SECTION if label == none else int(label) for label in labels],
                  confidence, total)


def naming_cost(costs: np.ndarray, knowledge_base: KnowledgeBase) -> float:
    """
    Return the cost of the best naming of rooms with these ``room_costs`` rows.

    The same as ``name_rooms(...).cost`` without the confidences: for comparing ways to
    cut a home into rooms.
    """
    if not costs.shape[0]:
        return 0.0
    return _solve(costs, _slots(costs, knowledge_base))[1]


def _slots(costs: np.ndarray, knowledge_base: KnowledgeBase) -> list[tuple[int, float]]:
    """Return the columns of the assignment: (label, count cost), one per possible room."""
    priors = knowledge_base.room_priors
    count = costs.shape[0]
    slots = []
    for label, section in enumerate(knowledge_base.section_names):
        prior = priors.sections.get(section)
        marginal = count_costs(prior, count) if prior is not None else [0.0] * count
        slots.extend((label, cost) for cost in marginal)
    slots.extend((costs.shape[1] - 1, 0.0) for _ in range(count))
    return slots


def _solve(costs: np.ndarray, slots: list[tuple[int, float]]) -> tuple[list[int], float]:
    labels = np.array([label for label, _ in slots])
    extra = np.array([cost for _, cost in slots])
    matrix = np.clip(costs[:, labels] + extra[None, :], -_FORBIDDEN, _FORBIDDEN)
    rows, columns = linear_sum_assignment(matrix)
    chosen = [0] * costs.shape[0]
    for row, column in zip(rows, columns):
        chosen[row] = int(labels[column])
    return chosen, float(matrix[rows, columns].sum())


def _odds(delta: float) -> float:
    return 1.0 / (1.0 + math.exp(-min(max(delta, 0.0), 50.0)))
