"""
From a contextual query to the paper's sequence of basic tasks, as plain data.

The sequences are the paper's (figure "query classes"):

- ``Bring[o, p]``: find(o) -> navigate(o) -> pickup(o) -> navigate(p) -> drop(o)
- ``Navigate[p]``: navigate(p)
- ``Find[o]``: navigate(o)
- ``Swap[a, b]``: find(a) -> navigate(a) -> pickup(a) -> find(b) -> navigate(b) -> drop(a)
  -> pickup(b) -> navigate(a origin) -> drop(b)

The constants mirror ``esni_interfaces/msg/BasicTask`` (checked by a test), so this module
needs no ROS.
"""

from dataclasses import dataclass
import functools
from typing import Optional

from esni_core import room_names
from esni_core.knowledge import KnowledgeBase, load_knowledge_base
from esni_language.parser import ContextualQuery, USER

# BasicTask.action
FIND = 1
NAVIGATE = 2
PICKUP = 3
DROP = 4
ACTION_NAMES = {FIND: 'find', NAVIGATE: 'navigate', PICKUP: 'pickup', DROP: 'drop'}

# BasicTask.target_type
TARGET_OBJECT = 1   # an object name or category
TARGET_SECTION = 2  # a section name
TARGET_USER = 3     # wherever the user is, resolved at execution
TARGET_ORIGIN = 4   # the cell the named object was first picked up from
TARGET_TYPE_NAMES = {TARGET_OBJECT: 'object', TARGET_SECTION: 'section', TARGET_USER: 'user',
                     TARGET_ORIGIN: 'origin'}


@dataclass(frozen=True)
class BasicTask:
    """One step of a plan: an action on a target (``navigate(banana)``)."""

    action: int
    target_type: int
    target: str
    text: str

    @property
    def action_name(self) -> str:
        """Return the action's name (find, navigate, pickup, drop)."""
        return ACTION_NAMES[self.action]

    def to_dict(self) -> dict:
        """Return the step as JSON-friendly data."""
        return {'action': self.action_name, 'target_type': TARGET_TYPE_NAMES[self.target_type],
                'target': self.target, 'text': self.text}


@dataclass(frozen=True)
class TaskPlan:
    """A parsed command: its query and the basic tasks that carry it out."""

    command: str
    query: str
    args: tuple[str, ...]
    steps: tuple[BasicTask, ...]

    def to_dict(self) -> dict:
        """Return the plan as JSON-friendly data."""
        return {'query': self.query, 'args': list(self.args),
                'steps': [step.to_dict() for step in self.steps]}


def task(action: int, target: str, target_type: int = TARGET_OBJECT) -> BasicTask:
    """Return a basic task with its paper-style text (``pickup(banana)``)."""
    # A section reference in words: navigate(second bedroom), never navigate(bedroom 2).
    said = room_names.phrase(target) if target_type == TARGET_SECTION else \
        target.replace('_', ' ')
    text = f'{ACTION_NAMES[action]}({said} origin)' if target_type == TARGET_ORIGIN \
        else f'{ACTION_NAMES[action]}({said})'
    return BasicTask(action, target_type, target, text)


def place_type(place: str, knowledge_base: Optional[KnowledgeBase] = None) -> int:
    """
    Return the target type of a place argument: user, section or object.

    A section may be a room reference of the parser (``bedroom_2``, the second bedroom:
    ``esni_core.room_names``). Without a knowledge base, names that are not ``user`` are
    taken for sections unless they are objects of the shipped knowledge base.
    """
    if place == USER:
        return TARGET_USER
    knowledge_base = knowledge_base or _shipped_knowledge_base()
    if room_names.reference_kind(place) in knowledge_base.sections:
        return TARGET_SECTION
    return TARGET_OBJECT


@functools.lru_cache(maxsize=1)
def _shipped_knowledge_base() -> KnowledgeBase:
    return load_knowledge_base()


def plan_steps(query: ContextualQuery,
               knowledge_base: Optional[KnowledgeBase] = None) -> list[BasicTask]:
    """
    Return the basic tasks of ``query`` in execution order.

    :raises ValueError: for an unknown query kind or the wrong number of arguments.
    """
    expected = {'Bring': 2, 'Navigate': 1, 'Find': 1, 'Swap': 2}
    if query.kind not in expected:
        raise ValueError(f'unknown query {query.kind!r}: use one of {", ".join(expected)}')
    if len(query.args) != expected[query.kind]:
        raise ValueError(f'{query.kind} takes {expected[query.kind]} argument(s), got '
                         f'{len(query.args)}: {list(query.args)}')
    if query.kind == 'Bring':
        thing, place = query.args
        return [task(FIND, thing), task(NAVIGATE, thing), task(PICKUP, thing),
                task(NAVIGATE, place, place_type(place, knowledge_base)), task(DROP, thing)]
    if query.kind == 'Navigate':
        place = query.args[0]
        return [task(NAVIGATE, place, place_type(place, knowledge_base))]
    if query.kind == 'Find':
        return [task(NAVIGATE, query.args[0])]
    first, second = query.args
    return [task(FIND, first), task(NAVIGATE, first), task(PICKUP, first),
            task(FIND, second), task(NAVIGATE, second), task(DROP, first),
            task(PICKUP, second), task(NAVIGATE, first, TARGET_ORIGIN), task(DROP, second)]


def make_plan(command: str, query: ContextualQuery,
              knowledge_base: Optional[KnowledgeBase] = None) -> TaskPlan:
    """Return the task plan of a parsed command."""
    return TaskPlan(command, query.kind, tuple(query.args),
                    tuple(plan_steps(query, knowledge_base)))
