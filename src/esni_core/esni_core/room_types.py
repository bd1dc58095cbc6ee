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
from functools import lru_cache
import math
from typing import Iterable, Optional, Sequence

from esni_core.knowledge import KnowledgeBase, RoomPrior
import numpy as np
from scipy.optimize import linear_sum_assignment

NO_SECTION = -1
_FORBIDDEN = 1e9       # the cost of an impossible slot (finite: the solver needs numbers)
_PAST_COUNT = 3.0      # extra nats per room beyond a count list, on top of its last ratio
_PAST_SLOTS = 4        # slots kept beyond a count list (the next would cost 12+ nats more)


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


def corridor_shaped(area_m2, radius_m, knowledge_base: KnowledgeBase):
    """
    Return whether a room is shaped like a corridor: too narrow, or long for its width.

    Element-wise for arrays of rooms.

    :param radius_m: the radius of the largest circle that fits in the room [m].
    """
    priors = knowledge_base.room_priors
    radius_m = np.asarray(radius_m, dtype=float)
    return np.logical_or(radius_m < priors.narrow_m,
                         np.asarray(area_m2) > priors.corridor_ratio * (2 * radius_m) ** 2)


def object_evidence(objects: Iterable[str], knowledge_base: KnowledgeBase) -> np.ndarray:
    """
    Return the log-likelihood of the objects per label: sections in file order, then none.

    Objects the knowledge base does not know say nothing.
    """
    vectors = _evidence_vectors(knowledge_base)
    evidence = np.zeros(len(knowledge_base.section_names) + 1)
    for name in objects:
        vector = vectors.get(name)
        if vector is not None:
            evidence += vector
    return evidence


@lru_cache(maxsize=8)
def _evidence_vectors(knowledge_base: KnowledgeBase) -> dict[str, np.ndarray]:
    """Return each object kind's log-likelihood per label (computed once per knowledge base)."""
    priors = knowledge_base.room_priors
    sections = knowledge_base.section_names
    vectors = {}
    for name, info in knowledge_base.objects.items():
        share = priors.movable if info.movable else 1.0
        weights = np.array([info.sections.get(section, 0.0) for section in sections])
        floor = priors.key_floor if info.key else priors.object_floor
        vectors[name] = share * np.append(np.log(weights + floor),
                                          math.log(priors.object_in_no_section))
    return vectors


def room_costs(rooms: Sequence[Room], knowledge_base: KnowledgeBase, *,
               objects_seen: bool = True) -> np.ndarray:
    """
    Return ``cost[room, label]`` = -log P(label | room) up to a constant, without counts.

    Labels are the sections in file order, then none (the last column).

    :param objects_seen: False for rooms whose objects nobody has looked for (a floor plan):
        then an empty room is not evidence against a section.
    """
    evidence = np.array([object_evidence(room.objects, knowledge_base) for room in rooms]) \
        if rooms else np.zeros((0, len(knowledge_base.section_names) + 1))
    return cost_rows(np.array([room.area_m2 for room in rooms]), evidence,
                     np.array([bool(room.objects) for room in rooms]),
                     np.array([room.hub for room in rooms]),
                     np.array([room.narrow for room in rooms]), knowledge_base,
                     objects_seen=objects_seen)


def cost_rows(area_m2: np.ndarray, evidence: np.ndarray, has_objects: np.ndarray,
              hub: np.ndarray, narrow: np.ndarray, knowledge_base: KnowledgeBase, *,
              objects_seen: bool = True) -> np.ndarray:
    """
    Return ``room_costs`` for many rooms given as arrays (one entry per room).

    :param evidence: ``object_evidence`` of each room's objects, one row per room.
    """
    known, median, spread, hub_odds, narrow_odds = _place_priors(knowledge_base)
    area = np.log(np.maximum(np.asarray(area_m2, dtype=float), 1e-3))[:, None]
    z = (area - median[None, :]) / spread[None, :]
    place = (-np.log(spread)[None, :] - 0.5 * z * z
             + np.outer(np.asarray(hub, dtype=float), hub_odds)
             + np.outer(np.asarray(narrow, dtype=float), narrow_odds))
    costs = -np.where(known[None, :], place, 0.0) - evidence
    if objects_seen:
        costs[:, :-1] += np.where(np.asarray(has_objects), 0.0,
                                  knowledge_base.room_priors.empty_room)[:, None]
    return costs


@lru_cache(maxsize=8)
def _place_priors(knowledge_base: KnowledgeBase) -> tuple[np.ndarray, ...]:
    """
    Return per label: whether it has a prior, ln(median area), spread, hub and narrow.

    The area is log-normal, so log p(area) = -ln(spread) - z^2 / 2 (+ a constant), with
    z = (ln(area) - ln(median)) / spread; hub and narrow are log-odds.
    """
    priors = knowledge_base.room_priors
    labels = [priors.sections.get(name) for name in knowledge_base.section_names]
    labels.append(priors.no_section)
    known = np.array([prior is not None for prior in labels])
    filled = [prior or RoomPrior(1.0, 1.0) for prior in labels]
    return (known, np.log([prior.area_m2 for prior in filled]),
            np.array([prior.area_spread for prior in filled]),
            np.array([prior.hub for prior in filled]),
            np.array([prior.narrow for prior in filled]))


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
               objects_seen: bool = True, bias: Optional[np.ndarray] = None) -> Naming:
    """
    Return the most probable section (or none) of every room, decided for the home at once.

    :param objects_seen: see ``room_costs``.
    :param bias: costs added to ``room_costs`` (``[room, label]``), e.g. to keep the names
        rooms had before.
    """
    if not rooms:
        return Naming([], [], 0.0)
    costs = room_costs(rooms, knowledge_base, objects_seen=objects_seen)
    if bias is not None:
        costs = costs + bias
    labels, total = _solve(costs, knowledge_base)
    confidence = []
    for row, label in enumerate(labels):
        forced = costs.copy()
        forced[row, label] = _FORBIDDEN
        _, other = _solve(forced, knowledge_base)
        confidence.append(_odds(other - total))
    none = costs.shape[1] - 1
    return Naming([NO_SECTION if label == none else int(label) for label in labels],
                  confidence, total)


class HomeNaming:
    """
    The best naming of a home's rooms, for costing a change to a few of its rooms quickly.

    ``changed`` and ``changed_to_pairs`` keep the other rooms' labels and give the new rooms
    their best labels given those: an upper bound of the best naming after the change (the
    others might relabel too), exact enough to rank moves, which are then costed in full.
    """

    def __init__(self, costs: np.ndarray, knowledge_base: KnowledgeBase):
        self.costs = costs
        self.labels, self.cost = _solve(costs, knowledge_base) if costs.shape[0] else ([], 0.0)
        count = costs.shape[1]
        self._counts = np.bincount(np.array(self.labels, dtype=int), minlength=count)
        self._cumulative = np.zeros((count, costs.shape[0] + 3))
        priors = knowledge_base.room_priors
        for label, section in enumerate(knowledge_base.section_names):
            prior = priors.sections.get(section)
            if prior is not None and prior.count:
                steps = count_costs(prior, costs.shape[0] + 2)
                self._cumulative[label, 1:] = np.cumsum(np.clip(steps, -_FORBIDDEN, _FORBIDDEN))

    def changed(self, removed: Sequence[int], room: np.ndarray) -> float:
        """
        Return the cost after rooms ``removed`` (row indices) give way to one new room.

        :param room: the new room's ``room_costs`` row (a join of the removed rooms).
        """
        kept, counts = self._without(removed)
        one, _ = self._next_rooms(counts)
        return kept + float(np.min(np.ravel(room) + one))

    def changed_to_pairs(self, removed: int, first: np.ndarray, second: np.ndarray
                         ) -> np.ndarray:
        """
        Return the cost after room ``removed`` gives way to two, for many pairs at once.

        For costing every cut of one room: ``first[i]`` and ``second[i]`` are the cost rows
        of its two parts at cut i.
        """
        kept, counts = self._without([removed])
        _, pair = self._next_rooms(counts)
        total = first[:, :, None] + second[:, None, :] + pair[None, :, :]
        return kept + total.reshape(total.shape[0], -1).min(axis=1)

    def _without(self, removed: Sequence[int]) -> tuple[float, np.ndarray]:
        """Return the cost of the naming without rooms ``removed``, and its label counts."""
        counts = self._counts.copy()
        kept = self.cost - self._count_cost(self._counts)
        for row in removed:
            label = self.labels[row]
            kept -= self.costs[row, label]
            counts[label] -= 1
        return kept + self._count_cost(counts), counts

    def _next_rooms(self, counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """
        Return the count cost of one more room per label, and of two more per label pair.

        ``pair[a, b]`` for a room of label a and one of label b; on the diagonal, two rooms
        of one label.
        """
        labels = np.arange(self.costs.shape[1])
        cumulative = self._cumulative
        one = cumulative[labels, counts + 1] - cumulative[labels, counts]
        pair = one[:, None] + one[None, :]
        np.fill_diagonal(pair, cumulative[labels, counts + 2] - cumulative[labels, counts])
        return one, pair

    def _count_cost(self, counts: np.ndarray) -> float:
        return float(self._cumulative[np.arange(counts.size), counts].sum())


@lru_cache(maxsize=64)
def _slots(rooms: int, knowledge_base: KnowledgeBase) -> tuple[np.ndarray, np.ndarray]:
    """
    Return the columns of the assignment for ``rooms`` rooms: (label, count cost) arrays.

    One column per possible room of each section, with the count cost of being that many-th
    room of the kind, and ``rooms`` columns for none.
    """
    priors = knowledge_base.room_priors
    labels: list[int] = []
    extra: list[float] = []
    for label, section in enumerate(knowledge_base.section_names):
        prior = priors.sections.get(section)
        if prior is None or not prior.count:
            marginal = [0.0] * rooms
        else:
            # Past the count list each room costs _PAST_COUNT more: a few such slots are
            # enough, more would cost more than calling the rooms none.
            marginal = count_costs(prior, min(rooms, len(prior.count) + _PAST_SLOTS))
        labels.extend([label] * len(marginal))
        extra.extend(marginal)
    labels.extend([len(knowledge_base.section_names)] * rooms)
    extra.extend([0.0] * rooms)
    return np.array(labels), np.array(extra)


def _solve(costs: np.ndarray, knowledge_base: KnowledgeBase) -> tuple[list[int], float]:
    labels, extra = _slots(costs.shape[0], knowledge_base)
    matrix = np.clip(costs[:, labels] + extra[None, :], -_FORBIDDEN, _FORBIDDEN)
    rows, columns = linear_sum_assignment(matrix)
    chosen = [0] * costs.shape[0]
    for row, column in zip(rows, columns):
        chosen[row] = int(labels[column])
    return chosen, float(matrix[rows, columns].sum())


def _odds(delta: float) -> float:
    return 1.0 / (1.0 + math.exp(-min(max(delta, 0.0), 50.0)))
