"""
The commander's task queue: commands in, one task at a time, a status at every change.

Pure Python, no rclpy. :class:`Commander` gives every received command a task id (from
1, in arrival order, also to refusals) and handles it:

- a **query** (``Bring``, ``Navigate``, ``Find``, ``Swap``) is ACCEPTED and queued; the
  worker thread takes tasks in order: STARTED (the plan is published just before), RUNNING
  at each basic task, then SUCCEEDED, FAILED or CANCELED; or REFUSED before any move, when
  a room it goes to is in doubt (the executor decides: not on the map, or not surely);
- a command arriving while ``queue_size`` tasks already wait is REFUSED (queue full);
- a **refusal** of the parser is REFUSED with its reason;
- a **statement** ("I am in the bedroom") updates the user's place at once: SUCCEEDED;
- a **cancel** ("stop") is handled at once, not queued: the running task is canceled (it
  ends CANCELED once the robot stopped and put down what it carried) and the cancel
  command itself ends SUCCEEDED saying what is stopped, or that nothing runs.

**Asking instead of guessing** (:mod:`esni_commander.confirmation`). A query that the
policy wants confirmed (heard or parsed without enough confidence) is ASKING, its message
the question, and is not queued. One question waits at a time; the next command answers it
and is a task of its own:

- yes: the answer ends SUCCEEDED ("OK."), then the asked task is ACCEPTED and goes on as
  any other (a yes heard below ``min_speech_confidence`` is asked again instead);
- no, or a cancel ("never mind"): the answer ends SUCCEEDED ("OK."), the asked task
  CANCELED ("OK, I will not do that.");
- a correction (the answer parses as a query, also any new query): the asked task ends
  CANCELED saying that the next command replaces it, and the answer is handled as a new
  command, so it may be asked about in turn;
- a statement is handled as one and the question keeps waiting;
- anything else ends REFUSED with the question again, shorter, and the question waits
  ``timeout`` seconds more;
- no answer within ``timeout`` seconds: the asked task ends REFUSED ("I did not hear an
  answer to my question, so I did nothing.", ``NOT_CONFIRMED``); a timer thread of its own
  ends it, and :meth:`Commander.stop` ends a waiting question CANCELED.

A pure yes or no when nothing is asked is REFUSED, saying so.

Statuses go to ``publish_status`` (the node publishes them on ``esni/task_status``, and
the final ones' messages on ``esni/reply``) and to the task's own listener (the node's
``esni/execute`` goals).
"""

from collections import deque
from dataclasses import dataclass
import math
import threading
from typing import Callable, Optional

from esni_commander import confirmation
from esni_commander.confirmation import Answer, ConfirmationPolicy
from esni_commander.execution import ExecutionResult, Executor
from esni_core.codes import ExecuteError, FINAL_STATES, TaskState
from esni_core.knowledge import KnowledgeBase
from esni_language.parser import IMMOVABLE, ParseResult
from esni_language.plans import BasicTask, make_plan, TaskPlan

# The ExecuteTask error code of a plan that ended so; any other end is STEP_FAILED. An
# executor refuses a plan only for a room in doubt.
_RESULT_CODES = {TaskState.SUCCEEDED: ExecuteError.NONE,
                 TaskState.CANCELED: ExecuteError.CANCELED,
                 TaskState.REFUSED: ExecuteError.UNSURE_ROOM}

KIND_QUERY = 'query'
KIND_STATEMENT = 'statement'
KIND_CANCEL = 'cancel'
KIND_REFUSAL = 'refusal'
KIND_ANSWER = 'answer'


@dataclass(frozen=True)
class Status:
    """One status of a task, as ``esni_interfaces/TaskStatus``."""

    task_id: int
    command: str
    state: TaskState
    step_index: int = 0
    step_count: int = 0
    current_step: str = ''
    message: str = ''
    robot_steps: int = 0
    spoken: bool = False  # a RUNNING status whose message the user must hear now

    @property
    def final(self) -> bool:
        """Return whether this status ends its task."""
        return self.state in FINAL_STATES

    def __str__(self) -> str:
        step = f' {self.current_step}' if self.current_step else ''
        return f'#{self.task_id} {self.state.name}{step}: {self.message}'


StatusListener = Callable[[Status], None]


class Task:
    """One received command and what became of it."""

    def __init__(self, task_id: int, command: str, kind: str, plan: Optional[TaskPlan] = None,
                 listener: Optional[StatusListener] = None):
        self.id = task_id
        self.command = command
        self.kind = kind
        self.plan = plan
        self.listener = listener
        self.cancel = threading.Event()  # set to stop the running plan
        self.done = threading.Event()    # set once the final status is out
        self.statuses: list[Status] = []
        self.error_code = ExecuteError.NONE
        self.result: Optional[ExecutionResult] = None

    @property
    def final(self) -> Optional[Status]:
        """Return the final status, or None while the task is not over."""
        return self.statuses[-1] if self.statuses and self.statuses[-1].final else None

    @property
    def success(self) -> bool:
        """Return whether the task ended SUCCEEDED."""
        return self.final is not None and self.final.state is TaskState.SUCCEEDED

    def wait(self, timeout: Optional[float] = None) -> bool:
        """Wait for the final status; return whether it came within ``timeout`` [s]."""
        return self.done.wait(timeout)


class TaskQueue:
    """A bounded FIFO of tasks waiting for the worker (guarded by the Commander's lock)."""

    def __init__(self, size: int):
        if size < 1:
            raise ValueError(f'queue size {size} must be at least 1')
        self.size = size
        self._tasks: deque[Task] = deque()

    def __len__(self) -> int:
        return len(self._tasks)

    @property
    def full(self) -> bool:
        """Return whether no task can be added."""
        return len(self._tasks) >= self.size

    def put(self, task: Task) -> bool:
        """Append ``task``; return False (and keep nothing) if the queue is full."""
        if self.full:
            return False
        self._tasks.append(task)
        return True

    def pop(self) -> Optional[Task]:
        """Return and remove the oldest task, or None if empty."""
        return self._tasks.popleft() if self._tasks else None

    def remove(self, task: Task) -> bool:
        """Remove ``task``; return whether it was waiting."""
        try:
            self._tasks.remove(task)
        except ValueError:
            return False
        return True

    def drain(self) -> list[Task]:
        """Remove and return every waiting task."""
        tasks = list(self._tasks)
        self._tasks.clear()
        return tasks


@dataclass
class Question:
    """The question waiting for an answer: the asked task, its parse and its timer."""

    task: Task
    result: ParseResult
    said: str                # the request in the user's words (confirmation.request)
    timer: threading.Timer


def refusal_message(result: ParseResult) -> str:
    """Return the reply for a parser refusal ("Sorry, I can't do that: the bed ...")."""
    refusal = result.refusal
    reason = refusal.reason if refusal is not None else 'I did not understand that.'
    if refusal is not None and refusal.code == IMMOVABLE:
        reason = reason[:1].lower() + reason[1:]
        return "Sorry, I can't do that: " + reason.replace(': ', '; ', 1)
    return reason


class Commander:
    """
    Queue commands and run their plans one at a time on an executor's worker thread.

    :param executor: runs plans (:class:`esni_commander.execution.Executor`).
    :param parse: text -> :class:`esni_language.parser.ParseResult` (``Parser.parse``).
    :param publish_status: called with every status, in order, from the calling thread.
    :param publish_plan: called with a task's plan just before its STARTED status.
    :param queue_size: most tasks waiting behind the running one.
    :param confirmation: when to ask back (the default policy when None); ``confirmation``
        may be replaced at any time, and the next question follows the new one.
    """

    def __init__(self, executor: Executor, parse: Callable[[str], ParseResult],
                 knowledge_base: KnowledgeBase, publish_status: StatusListener,
                 publish_plan: Optional[Callable[[Task], None]] = None, queue_size: int = 10,
                 confirmation: Optional[ConfirmationPolicy] = None):
        self.executor = executor
        self.knowledge_base = knowledge_base
        self.confirmation = confirmation or ConfirmationPolicy()
        self._parse = parse
        self._publish_status = publish_status
        self._publish_plan = publish_plan
        # One lock for ids, the queue and the running task, so that statuses keep the
        # order in which commands arrived.
        self._lock = threading.RLock()
        self._wake = threading.Condition(self._lock)
        self._queue = TaskQueue(queue_size)
        self._next_id = 1
        self._running: Optional[Task] = None
        self._question: Optional[Question] = None
        self._closing = False
        self._worker: Optional[threading.Thread] = None

    # --- life cycle ---------------------------------------------------------------------

    def start(self) -> None:
        """Start the worker thread."""
        if self._worker is None:
            self._worker = threading.Thread(target=self._work, name='commander-worker',
                                            daemon=True)
            self._worker.start()

    def stop(self, timeout: float = 10.0) -> None:
        """Cancel the running task, end the waiting ones (and a question) CANCELED, join."""
        with self._lock:
            self._closing = True
            waiting = self._queue.drain()
            question = self._end_question()
            if question is not None:
                waiting.insert(0, question.task)
            if self._running is not None:
                self._running.cancel.set()
            self._wake.notify_all()
        if question is not None and question.timer.ident is not None and \
                question.timer is not threading.current_thread():
            question.timer.join(timeout)  # a timer firing now finds no question and returns
        for task in waiting:
            self._finish(task, TaskState.CANCELED, 'I am shutting down: I did not start this '
                         'task.', ExecuteError.CANCELED)
        if self._worker is not None:
            self._worker.join(timeout)

    @property
    def running(self) -> Optional[Task]:
        """Return the task being executed, or None."""
        with self._lock:
            return self._running

    @property
    def waiting(self) -> int:
        """Return how many tasks wait in the queue."""
        with self._lock:
            return len(self._queue)

    @property
    def question(self) -> Optional[Question]:
        """Return the question waiting for an answer, or None."""
        with self._lock:
            return self._question

    @property
    def queue_size(self) -> int:
        """Return the most tasks that may wait."""
        return self._queue.size

    # --- commands -----------------------------------------------------------------------

    def submit(self, text: str, listener: Optional[StatusListener] = None,
               confidence: float = 1.0) -> Task:
        """
        Take one command: parse it, then queue, ask about, refuse or handle it at once.

        While a question waits, the command is its answer (module docstring).

        :param listener: called with every status of this task (after publish_status).
        :param confidence: how sure the hearing is of ``text``, 0 to 1 (1 for typed text;
            ``esni_interfaces/Utterance.confidence`` for speech).
        :returns: the task; ``task.done`` is already set unless it was queued or asked.
        """
        text = '' if text is None else str(text)
        try:
            confidence = float(confidence)
        except (TypeError, ValueError):
            confidence = 0.0
        if math.isnan(confidence):
            confidence = 0.0  # a hearing that cannot say how sure it is is not sure
        with self._lock:
            task_id = self._next_id
            self._next_id += 1
            if self._question is not None:
                answer = confirmation.classify_answer(text, self._parse)
                if answer.kind not in (confirmation.CORRECTION, confirmation.STATEMENT):
                    return self._answer(task_id, text, answer, listener, confidence)
                result = answer.result
                if answer.kind == confirmation.CORRECTION:
                    question = self._end_question()
                    self._finish(question.task, TaskState.CANCELED, confirmation.REPLACED,
                                 ExecuteError.CANCELED)
            else:
                result = self._parse(text)
                if not result.ok and confirmation.pure_answer(text) is not None:
                    task = Task(task_id, text, KIND_ANSWER, listener=listener)
                    self._finish(task, TaskState.REFUSED, confirmation.NOTHING_ASKED,
                                 ExecuteError.NOT_UNDERSTOOD)
                    return task
            if result.user_location:
                self.executor.set_user_place(result.user_location)
            if result.query is not None:
                return self._take_query(task_id, text, result, listener, confidence)
            if result.is_statement:
                task = Task(task_id, text, KIND_STATEMENT, listener=listener)
                self._finish(task, TaskState.SUCCEEDED, result.message())
                return task
            if result.is_cancel:
                task = Task(task_id, text, KIND_CANCEL, listener=listener)
                self._finish(task, TaskState.SUCCEEDED, self._cancel_running())
                return task
            task = Task(task_id, text, KIND_REFUSAL, listener=listener)
            self._finish(task, TaskState.REFUSED, refusal_message(result),
                         ExecuteError.NOT_UNDERSTOOD)
            return task

    def _take_query(self, task_id: int, text: str, result: ParseResult,
                    listener: Optional[StatusListener], confidence: float) -> Task:
        try:
            plan = make_plan(text, result.query, self.knowledge_base)
        except ValueError as error:
            task = Task(task_id, text, KIND_REFUSAL, listener=listener)
            self._finish(task, TaskState.REFUSED, f'Sorry, I cannot plan that: {error}.',
                         ExecuteError.NOT_UNDERSTOOD)
            return task
        task = Task(task_id, text, KIND_QUERY, plan, listener)
        if self._closing:
            self._finish(task, TaskState.REFUSED, 'Sorry, I am shutting down.',
                         ExecuteError.QUEUE_FULL)
            return task
        if self.confirmation.asks(result, confidence):
            self._ask(task, result, heard=confidence < 1.0)
            return task
        self._queue_query(task, result)
        return task

    def _queue_query(self, task: Task, result: ParseResult) -> None:
        text, plan = task.command, task.plan
        if self._queue.full:
            self._finish(task, TaskState.REFUSED, f'Sorry, my queue is full ({self._queue.size} '
                         f'commands are waiting, the most it holds), so I cannot take {text!r} '
                         'now. Please ask again when I have finished one.',
                         ExecuteError.QUEUE_FULL)
            return
        ahead = len(self._queue) + (self._running is not None)
        later = f' I will do it after {ahead} other task{"s" if ahead > 1 else ""}.' \
            if ahead else ''
        self._emit(task, Status(task.id, text, TaskState.ACCEPTED, step_count=len(plan.steps),
                                message=f'{result.message()}{later}'))
        self._queue.put(task)
        self._wake.notify_all()

    # --- the question ---------------------------------------------------------------------

    def _ask(self, task: Task, result: ParseResult, heard: bool) -> None:
        said = confirmation.request(result.query, self.knowledge_base)
        self._question = Question(task, result, said, self._timer(task))
        self._emit(task, Status(task.id, task.command, TaskState.ASKING,
                                step_count=len(task.plan.steps),
                                message=confirmation.question(said, heard)))
        self._question.timer.start()

    def _timer(self, task: Task) -> threading.Timer:
        timer = threading.Timer(self.confirmation.timeout, self._on_timeout, (task,))
        timer.name = f'commander-question-{task.id}'
        timer.daemon = True
        return timer

    def _end_question(self) -> Optional[Question]:
        """Take the waiting question away (its timer stopped); return it, or None."""
        question, self._question = self._question, None
        if question is not None:
            question.timer.cancel()
        return question

    def _on_timeout(self, task: Task) -> None:
        with self._lock:
            question = self._question
            # A timer canceled or replaced just as it fired finds another question here.
            if question is None or question.task is not task or \
                    question.timer is not threading.current_thread():
                return
            self._question = None
            self._finish(task, TaskState.REFUSED, confirmation.NO_ANSWER,
                         ExecuteError.NOT_CONFIRMED)

    def _answer(self, task_id: int, text: str, answer: Answer,
                listener: Optional[StatusListener], confidence: float) -> Task:
        """Handle a yes, a no, a cancel or an unclear answer to the waiting question."""
        question = self._question
        task = Task(task_id, text, KIND_ANSWER, listener=listener)
        yes = answer.kind == confirmation.YES and self.confirmation.trusts_yes(confidence)
        if yes or answer.kind in (confirmation.NO, confirmation.CANCEL):
            self._end_question()
            reply = confirmation.CONFIRMED
            if answer.kind == confirmation.CANCEL and self._running is not None:
                reply = f'{reply} {self._cancel_running()}'  # "stop" stops the robot too
            self._finish(task, TaskState.SUCCEEDED, reply)
            if yes:
                self._queue_query(question.task, question.result)
            else:
                self._finish(question.task, TaskState.CANCELED, confirmation.DECLINED,
                             ExecuteError.CANCELED)
            return task
        # Neither: ask again, and give the user the whole timeout again.
        question.timer.cancel()
        question.timer = self._timer(question.task)
        self._finish(task, TaskState.REFUSED, confirmation.ask_again(question.said),
                     ExecuteError.NOT_UNDERSTOOD)
        question.timer.start()
        return task

    def _cancel_running(self) -> str:
        running = self._running
        if running is None:
            return 'There is nothing to stop: I am not doing anything.'
        running.cancel.set()
        return f'OK, I am stopping {running.command!r}.'

    def cancel(self, task: Task) -> bool:
        """
        Cancel ``task``: stop it if it runs, take it out of the queue if it waits.

        A task that is asked about (ASKING) is canceled as a waiting one.

        :returns: whether the task was running, waiting or asked about.
        """
        with self._lock:
            if self._running is task:
                task.cancel.set()
                return True
            removed = self._queue.remove(task)
            if self._question is not None and self._question.task is task:
                self._end_question()
                removed = True
        if removed:
            self._finish(task, TaskState.CANCELED, 'Canceled before it started.',
                         ExecuteError.CANCELED)
        return removed

    # --- the worker ---------------------------------------------------------------------

    def _work(self) -> None:
        while True:
            with self._lock:
                while not self._closing and not len(self._queue):
                    self._wake.wait()
                if self._closing:
                    return
                task = self._queue.pop()
                self._running = task
            try:
                self._run(task)
            finally:
                with self._lock:
                    self._running = None

    def _run(self, task: Task) -> None:
        plan = task.plan
        count = len(plan.steps)
        if self._publish_plan is not None:
            self._publish_plan(task)
        self._emit(task, Status(task.id, task.command, TaskState.STARTED, step_count=count,
                                message=f'Starting {plan.query}[{", ".join(plan.args)}]: '
                                f'{count} basic task{"s" if count != 1 else ""}.'))

        current = [0, '', 0]  # the step running: index, text, robot steps at its start

        def on_step(index: int, total: int, step: BasicTask, steps: int) -> None:
            current[:] = [index, step.text, steps]
            self._emit(task, Status(task.id, task.command, TaskState.RUNNING, index, total,
                                    step.text, f'{step.text} ({index + 1} of {total})', steps))

        def on_say(sentence: str) -> None:
            index, text, steps = current
            self._emit(task, Status(task.id, task.command, TaskState.RUNNING, index, count,
                                    text, sentence, steps, spoken=True))

        try:
            result = self.executor.execute(plan, task.cancel, on_step, on_say)
        except Exception as error:  # noqa: B902 - a bug must still end the task
            result = ExecutionResult(TaskState.FAILED, f'Sorry, something went wrong: '
                                     f'{type(error).__name__}: {error}.', 0,
                                     reason='internal error')
        task.result = result
        code = _RESULT_CODES.get(result.state, ExecuteError.STEP_FAILED)
        index = result.failed_step if result.failed_step is not None else 0
        self._finish(task, result.state, result.message, code, result.robot_steps, index,
                     count)

    # --- statuses -----------------------------------------------------------------------

    def _emit(self, task: Task, status: Status) -> None:
        task.statuses.append(status)
        self._publish_status(status)
        if task.listener is not None:
            task.listener(status)

    def _finish(self, task: Task, state: TaskState, message: str,
                code: ExecuteError = ExecuteError.NONE,
                robot_steps: int = 0, step_index: int = 0,
                step_count: Optional[int] = None) -> None:
        count = step_count if step_count is not None else \
            (len(task.plan.steps) if task.plan is not None else 0)
        task.error_code = code
        self._emit(task, Status(task.id, task.command, state, step_index, count, '', message,
                                robot_steps))
        task.done.set()
