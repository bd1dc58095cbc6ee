"""
What the commander says: every sentence of a task's reply, built from plain values.

Pure Python, no rclpy. :mod:`esni_commander.execution` decides what happened and calls
these functions for the words, so the wording lives in one module and the executor in
another. Objects are knowledge-base names (``toy_car``) and are said the way the parser
says them (``esni_language.parser.spoken``: ``toy car``). Rooms come already said, as a
person calls them (``esni_core.room_names.person_names``: ``the bedroom next to the
bathroom``): a section id never reaches a sentence.

A failed step is said as ``I could not <do> (<step>): <why>.``, then what became of what the
robot held for the task; a canceled task as ``I stopped …``; a finished one by its query
(``I brought the apple to you in the bedroom.``). Sentences the executor noted on the way
(a leftover put down first) come before the reply.
"""

from typing import Callable, Mapping, Optional, Sequence

from esni_core.agent_view import KnownObject
from esni_core.grid import Cell
from esni_core.knowledge import KnowledgeBase
from esni_language.parser import spoken
from esni_language.plans import BasicTask, NAVIGATE, TARGET_SECTION, TARGET_USER, TaskPlan


def clause(message: str) -> str:
    """Return a node's message fit to end a sentence (no trailing period)."""
    message = message.strip().rstrip('.')
    return message or 'no reason given'


def _a(words: str) -> str:
    return f'an {words}' if words[:1] in 'aeiou' else f'a {words}'


def indefinite(name: str, knowledge_base: KnowledgeBase) -> str:
    """Return ``a computer``, ``an apple``, or ``any fruit`` for a category."""
    said = spoken(name)
    if name in knowledge_base.categories:
        return f'any {said}'
    return _a(said)


def the(name: str) -> str:
    """Return ``the living room`` for ``living_room``."""
    return f'the {spoken(name)}'


def you_in(room: str) -> str:
    """Return ``you in the bedroom``: where the user is (``room`` as said)."""
    return f'you in {room}'


def where_was(name: str) -> str:
    """Return ``where the cloth was``: an object's origin."""
    return f'where the {spoken(name)} was'


def place(room: Optional[str], cell: Optional[Cell]) -> str:
    """Return ``in the kitchen`` (``room`` as said), else ``at (x, y)``, else ``where I am``."""
    if room:
        return f'in {room}'
    if cell is None:
        return 'where I am'
    return f'at ({cell[0]}, {cell[1]})'


def _joined(items: Sequence[str], last: str) -> str:
    """Return ``a, b and c`` (``last`` = ``and``) or ``a or b``."""
    return items[0] if len(items) == 1 else f'{", ".join(items[:-1])} {last} {items[-1]}'


def unknown_room(asked: str, guess: Optional[tuple[str, str, str]],
                 known: Sequence[str]) -> str:
    """
    Return the refusal of a room the map does not have, asking about the likeliest one.

    :param asked: the room asked for, in words without article (``living room``).
    :param guess: the likeliest room: how it looks (``the large room next to the kitchen``),
        its telling object (``a sofa``) and what the robot calls it; None if none looks so.
    :param known: what the robot calls each room it knows.
    """
    if guess is not None:
        looks, telling, name = guess
        return f"I don't know {_a(asked)} here. {looks[:1].upper()}{looks[1:]} has " \
            f'{telling}; is that it? If so, say "{name}".'
    return f"I don't know {_a(asked)} here, and nothing I have seen looks like one. I know " \
        f'{_joined(known, "and")}.'


def unsure_room(asked: str, looks: str, confidence: float) -> str:
    """Return the refusal of a room the segmentation is not sure of (``confidence`` [1])."""
    return f'I am not sure which room is {asked}; I think it is {looks}, but I am only ' \
        f'{100 * confidence:.0f} % sure, so I will not go there on a guess.'


def which_room(asked: str, rooms: Sequence[str]) -> str:
    """Return the question for a description that fits several rooms (``asked``: words)."""
    return f'Which {asked} do you mean: {_joined(rooms, "or")}?'


def cannot_do(step_text: str, why: str) -> str:
    """Return ``I cannot do <step>: <why>.`` (a plan the executor cannot run)."""
    return f'I cannot do {step_text}: {why}.'


def could_not(doing: str, step_text: str, why: str) -> str:
    """Return ``I could not <doing> (<step>): <why>.``, the sentence of a failed step."""
    return f'I could not {doing} ({step_text}): {why}.'


def not_found(target: str, knowledge_base: KnowledgeBase, explore_error: str = '',
              stopped_after: int = 0) -> str:
    """
    Return the sentence of a find that found nothing.

    :param explore_error: why the exploration could not run, if it could not.
    :param stopped_after: the exploration's steps, when its budget ended it [steps].
    """
    not_seen = f'I could not find {indefinite(target, knowledge_base)}: I have not seen one'
    if explore_error:
        return f'{not_seen}, and I could not explore: {explore_error}.'
    if stopped_after:
        return f'{not_seen}, and I stopped exploring after {stopped_after} steps.'
    return f'{not_seen}.'


def gone_so_looked(name: str, where: str) -> str:
    """Return the note of a find whose remembered object is gone from ``where`` (a place)."""
    return f'I last saw the {spoken(name)} {where}; it is not there any more, so I looked ' \
        'for it.'


def not_found_again(name: str, steps: int) -> str:
    """Return the sentence of a search for a gone object that did not see it [steps]."""
    return f'I could not find the {spoken(name)}: it is not where I last saw it, and I did ' \
        f'not see it while I looked ({steps} steps).'


def kept_moving(name: str, places: Sequence[str]) -> str:
    """Return why the robot gave up on an object gone from every place it went to."""
    searches = len(places) - 1
    return f'the {spoken(name)} was gone from each place I went to for it ' \
        f'({_joined(list(dict.fromkeys(places)), "and")}), and I stopped after {searches} ' \
        f'search{"es" if searches != 1 else ""}'


def gone_let_me_look(name: str, where: str) -> str:
    """Return what the robot says as it starts to search for an object gone from ``where``."""
    return f'I last saw the {spoken(name)} {where}; it is not there any more. Let me look ' \
        'for it.'


def waiting_at_door(why: str, seconds: float) -> str:
    """Return what the robot says as it begins to wait at a closed door."""
    sentence = why[:1].upper() + why[1:]
    return f'{sentence}. I will wait up to {seconds:g} seconds for it to open.'


def door_waited(why: str, seconds: float) -> str:
    """Return a closed door's reason after the wait: ``…, and it stayed closed for 30 s``."""
    return f'{why}, and it stayed closed for {seconds:g} s'


def leftover_kept(name: str, reason: str) -> str:
    """Return why nothing can be picked up: the robot still holds ``name``."""
    return (f'I am still holding the {spoken(name)} and could not put it down ({reason}), so '
            'I cannot pick anything up.')


def leftover_put_down(name: str, where: str) -> str:
    """Return the note that what the robot held from before was put down ``where``."""
    return f'I put down the {spoken(name)} I was still holding {where}.'


def failed(sentence: str, held: str = '', put_where: Optional[str] = None,
           drop_refused: bool = False, reason: str = '') -> str:
    """
    Return a failure's reply: the step's sentence, then what became of the task's object.

    :param held: the name of what the robot picked up for the task ('' for nothing).
    :param put_where: where it was put down (a ``place``), None if it was not.
    :param drop_refused: every cell was refused before (so no second try was made).
    :param reason: why it could not be put down.
    """
    if put_where is not None:
        return f'{sentence} I put the {spoken(held)} down {put_where}.'
    if held and drop_refused:
        return f'{sentence} I am still holding the {spoken(held)}.'
    if held:
        return f'{sentence} I could not put the {spoken(held)} down ({reason}): I am still ' \
            'holding it.'
    return sentence


def canceled(stopped_where: str, held: str = '', put_where: Optional[str] = None,
             reason: str = '') -> str:
    """Return a cancel's reply: where the robot stopped, or what became of the held object."""
    if put_where is not None:
        return f'I stopped and put the {spoken(held)} down {put_where}.'
    if held:
        return f'I stopped, but I could not put the {spoken(held)} down ({reason}): I am ' \
            'still holding it.'
    return f'I stopped {stopped_where}.'


def with_notes(notes: Sequence[str], message: str) -> str:
    """Return the reply: the notes made on the way, then ``message``."""
    return ' '.join([*notes, message])


def succeeded(plan: TaskPlan, bindings: Mapping[str, KnownObject], user_room: str,
              where: Callable[[Cell], str], room: Callable[[str], str]) -> str:
    """
    Return the reply of a plan that was carried out, by its query.

    :param bindings: plan target -> the object it turned out to be.
    :param user_room: the room the user was taken to be in, as said.
    :param where: the ``place`` of a cell.
    :param room: a section target of the plan -> the room it was, as said.
    """
    if not plan.steps:
        return 'There was nothing to do.'

    def thing(name: str) -> str:
        obj = bindings.get(name)
        return spoken(obj.name if obj is not None else name)

    def destination(step: BasicTask) -> str:
        if step.target_type == TARGET_USER:
            return you_in(user_room)
        if step.target_type == TARGET_SECTION:
            return room(step.target)
        return f'the {thing(step.target)}'

    places = [step for step in plan.steps if step.action == NAVIGATE]
    last = places[-1] if places else None
    if plan.query == 'Bring' and plan.args and last is not None:
        return f'I brought the {thing(plan.args[0])} to {destination(last)}.'
    if plan.query == 'Navigate' and last is not None:
        if last.target_type == TARGET_USER:
            return f'I came to {you_in(user_room)}.'
        if last.target_type == TARGET_SECTION:
            return f'I am in {room(last.target)}.'
        return f'I am at the {thing(last.target)}.'
    if plan.query == 'Find' and plan.args:
        obj = bindings.get(plan.args[0])
        if obj is not None:
            return f'I found the {spoken(obj.name)} {where(obj.cell)}: I am next to it.'
    if plan.query == 'Swap' and len(plan.args) == 2:
        return f'I swapped the {thing(plan.args[0])} and the {thing(plan.args[1])}.'
    return f'I did {", ".join(step.text for step in plan.steps)}.'
