"""
Pure logic of the ros2cli stand-in: no rclpy here, so all of it is unit-tested directly.

- package and executable lookup for ``ros2 run`` (the ament index, ``<prefix>/lib/<pkg>``);
- interface type names (``pkg/Type``, ``pkg/msg/Type``, ``pkg/action/Type``) and import;
- YAML text to message fields (rosidl_runtime_py's ``set_message_fields`` semantics, with
  ``auto`` for a ``std_msgs/Header`` and ``now`` for a ``builtin_interfaces/Time``);
- message to YAML (rosidl_runtime_py's ``message_to_yaml``: fields in order, nested blocks,
  sequences and strings longer than the truncate length cut with a trailing ``'...'``);
- QoS choice for a subscriber from what the publishers offer, topic list lines, goal status
  names and the ``[ros2run]`` failure line.

rosidl_runtime_py is not published as a wheel, hence the re-implementation here.
"""

import array
from collections import OrderedDict
import copy
import enum
import functools
import importlib
import os
import re
import shlex
import signal
import sys
from typing import Any, Callable, Iterable, Optional, Sequence

from rosidl_parser.definition import AbstractNestedType, Array, BasicType, BoundedSequence
from rosidl_parser.definition import AbstractString, AbstractWString, NamespacedType
from rosidl_parser.definition import UnboundedSequence
import yaml

# REP-127 package names, as ament_index_python checks them (ASCII only).
PACKAGE_NAME_PATTERN = re.compile('[a-zA-Z0-9][a-zA-Z0-9_-]+', re.ASCII)
PACKAGES_INDEX = os.path.join('share', 'ament_index', 'resource_index', 'packages')
ROS2RUN_PREFIX = '[ros2run]:'
DEFAULT_TRUNCATE_LENGTH = 128
NOT_A_DICTIONARY = 'The passed value needs to be a dictionary in YAML format'


class GoalStatus(enum.IntEnum):
    """action_msgs/msg/GoalStatus's ``STATUS_*`` constants (here: no message import)."""

    UNKNOWN = 0
    ACCEPTED = 1
    EXECUTING = 2
    CANCELING = 3
    SUCCEEDED = 4
    CANCELED = 5
    ABORTED = 6


class PackageNotFound(Exception):
    """No prefix of AMENT_PREFIX_PATH has the package in its ament index."""

    def __init__(self, package_name: str):
        super().__init__(f"Package '{package_name}' not found")
        self.package_name = package_name


class MultipleExecutables(Exception):
    """More than one executable of the package has the requested name."""

    def __init__(self, paths: Sequence[str]):
        super().__init__('Multiple executables found:' + ''.join(f'\n- {p}' for p in paths))
        self.paths = list(paths)


# --- ros2 run -------------------------------------------------------------------------------

def ament_prefixes(environ: Optional[dict] = None) -> list[str]:
    """
    Return the AMENT_PREFIX_PATH entries in order (empty entries dropped).

    :param environ: the environment to read; ``os.environ`` by default.
    """
    value = (os.environ if environ is None else environ).get('AMENT_PREFIX_PATH', '')
    return [entry for entry in value.split(os.pathsep) if entry]


def get_package_prefix(package_name: str, prefixes: Optional[Iterable[str]] = None) -> str:
    """
    Return the first prefix whose ament index has the ``packages`` marker of the package.

    :param prefixes: install prefixes to search in order; AMENT_PREFIX_PATH by default.
    :raises PackageNotFound: for an invalid package name (REP-127) or an unknown package.
    """
    if PACKAGE_NAME_PATTERN.fullmatch(package_name) is None:
        raise PackageNotFound(package_name)
    for prefix in ament_prefixes() if prefixes is None else prefixes:
        if os.path.isfile(os.path.join(prefix, PACKAGES_INDEX, package_name)):
            return prefix
    raise PackageNotFound(package_name)


def get_executable_paths(package_name: str,
                         prefixes: Optional[Iterable[str]] = None) -> list[str]:
    """
    Return every executable file under ``<prefix>/lib/<package>``, walked in sorted order.

    Directories whose name starts with a dot are skipped (as ros2cli does).

    :raises PackageNotFound: see ``get_package_prefix``.
    """
    base = os.path.join(get_package_prefix(package_name, prefixes), 'lib', package_name)
    paths = []
    for dirpath, dirnames, filenames in os.walk(base):
        dirnames[:] = sorted(d for d in dirnames if not d.startswith('.'))
        for filename in sorted(filenames):
            path = os.path.join(dirpath, filename)
            if os.path.isfile(path) and os.access(path, os.X_OK):
                paths.append(path)
    return paths


def get_executable_path(package_name: str, executable_name: str,
                        prefixes: Optional[Iterable[str]] = None) -> Optional[str]:
    """
    Return the one executable of the package named exactly ``executable_name``, or None.

    :raises PackageNotFound: see ``get_package_prefix``.
    :raises MultipleExecutables: when several files match.
    """
    matches = [path for path in get_executable_paths(package_name, prefixes)
               if os.path.basename(path) == executable_name]
    if len(matches) > 1:
        raise MultipleExecutables(matches)
    return matches[0] if matches else None


def build_command(path: str, argv: Sequence[str], prefix: Optional[str] = None) -> list[str]:
    """Return the command line: the shell-split ``prefix``, the executable, ``argv`` untouched."""
    command = [path, *argv]
    if prefix is not None:
        command = shlex.split(prefix) + command
    return command


def failure_message(returncode: int) -> Optional[str]:
    """
    Return ros2run's line for a failed child (None for exit code 0).

    A negative code -N means the child died of signal N: the line names the signal as
    ``strsignal`` does (``[ros2run]: Segmentation fault``); otherwise
    ``[ros2run]: Process exited with failure N``.
    """
    if returncode == 0:
        return None
    if returncode < 0 and -returncode in signal.valid_signals():
        description = signal.strsignal(-returncode) or f'Signal {-returncode}'
        return f'{ROS2RUN_PREFIX} {description}'
    return f'{ROS2RUN_PREFIX} Process exited with failure {returncode}'


# --- interface types ------------------------------------------------------------------------

def parse_interface_type(identifier: str, kind: str = 'msg') -> tuple[str, str, str]:
    """
    Split ``pkg/Type`` or ``pkg/<kind>/Type`` into (package, kind, type name).

    :param kind: ``msg``, ``srv`` or ``action``.
    :raises ValueError: for any other shape (empty parts, wrong kind, too many slashes).
    """
    parts = identifier.split('/')
    if len(parts) == 2:
        parts.insert(1, kind)
    if len(parts) != 3 or not all(parts) or parts[1] != kind:
        raise ValueError(f"'{identifier}' is not a {kind} type of the form "
                         f"'pkg/Type' or 'pkg/{kind}/Type'")
    return parts[0], parts[1], parts[2]


def import_interface(identifier: str, kind: str = 'msg') -> type:
    """
    Import the Python class of an interface type (``pkg/msg/Type`` → ``pkg.msg.Type``).

    :raises ValueError: when the name is malformed or no such module or class exists.
    """
    package, kind, name = parse_interface_type(identifier, kind)
    try:
        module = importlib.import_module(f'{package}.{kind}')
        interface = getattr(module, name)
    except (ImportError, AttributeError) as error:
        raise ValueError(f"cannot import '{identifier}': {error}") from error
    if not isinstance(interface, type):
        raise ValueError(f"'{identifier}' is not an interface type")
    return interface


def type_name(msg_class: type) -> str:
    """Return the full name of a message class, e.g. ``std_msgs/msg/String``."""
    package, kind = msg_class.__module__.split('.')[:2]
    return f'{package}/{kind}/{msg_class.__name__}'


# --- YAML -> message ------------------------------------------------------------------------

def load_values(text: str) -> dict:
    """
    Parse the YAML values argument of ``ros2 topic pub``.

    :raises ValueError: with ros2cli's message when the YAML is not a mapping (or is invalid).
    """
    try:
        values = yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise ValueError(f'{NOT_A_DICTIONARY} ({error})'.replace('\n', ' ')) from error
    if not isinstance(values, dict):
        raise ValueError(NOT_A_DICTIONARY)
    return values


def _slot_types(msg: Any) -> dict:
    return dict(zip(msg.get_fields_and_field_types().keys(), msg.SLOT_TYPES))


def _namespaced_class(namespaced_type: NamespacedType) -> type:
    module = importlib.import_module('.'.join(namespaced_type.namespaces))
    return getattr(module, namespaced_type.name)


_HEADER = 'std_msgs.msg._header.Header'
_TIME = 'builtin_interfaces.msg._time.Time'


def _is_type(value: Any, qualified_name: str) -> bool:
    # Compare by module path: the message packages are imported lazily, not here.
    cls = type(value)
    return f'{cls.__module__}.{cls.__name__}' == qualified_name


def set_message_fields(msg: Any, values: dict, expand_header_auto: bool = False,
                       expand_time_now: bool = False) -> list[Callable[[Any], None]]:
    """
    Set the fields of ``msg`` from a (YAML-loaded) dictionary, recursively.

    Sub-messages take dictionaries, sequences of sub-messages lists of dictionaries, typed
    arrays lists of numbers; a scalar is converted with the field's Python type.

    :param expand_header_auto: ``auto`` for a ``std_msgs/Header`` keeps an empty header
        (frame_id '') whose stamp is set by a returned setter.
    :param expand_time_now: ``now`` for a ``builtin_interfaces/Time`` field is left to a
        returned setter.
    :returns: setters to call with a ``builtin_interfaces/Time`` (the current time) before
        each publication.
    :raises AttributeError: for a field the message does not have.
    :raises TypeError, ValueError, OverflowError: for a value the field cannot take.
    """
    setters: list[Callable[[Any], None]] = []
    _set_fields(msg, copy.deepcopy(values), setters, expand_header_auto, expand_time_now)
    return setters


def _is_numpy(value: Any, kind: str) -> bool:
    """
    Return whether ``value`` is a ``numpy.<kind>`` (``ndarray``, ``number``).

    numpy is not imported here: a message type with fixed-size arrays imports it, and a
    value can only be numpy's once it was. Verbs on other types (``ros2 param`` among them)
    then start without it, a fifth of their start-up.
    """
    numpy = sys.modules.get('numpy')
    return numpy is not None and isinstance(value, getattr(numpy, kind))


def _set_fields(msg: Any, values: Any, setters: list, header_auto: bool, time_now: bool):
    if not hasattr(values, 'items'):
        raise TypeError(f"Value '{values}' is expected to be a dictionary but is a "
                        f'{type(values).__name__}')
    for name, given in values.items():
        current = getattr(msg, name)
        field_type = type(current)
        if field_type is array.array:
            value = array.array(current.typecode, given)
        elif _is_numpy(current, 'ndarray'):
            value = sys.modules['numpy'].array(given, dtype=current.dtype)
        elif type(given) is field_type:
            value = given
        elif header_auto and given == 'auto' and _is_type(current, _HEADER):
            setters.append(functools.partial(setattr, current, 'stamp'))
            continue
        elif time_now and given == 'now' and _is_type(current, _TIME):
            setters.append(functools.partial(setattr, msg, name))
            continue
        else:
            try:
                value = field_type(given)
            except TypeError:
                # A sub-message: its constructor takes keywords only.
                value = field_type()
                _set_fields(value, given, setters, header_auto, time_now)
        rosidl_type = _slot_types(msg)[name]
        if isinstance(rosidl_type, AbstractNestedType) and \
                isinstance(rosidl_type.value_type, NamespacedType):
            element_class = _namespaced_class(rosidl_type.value_type)
            for index, element in enumerate(value):
                submsg = element_class()
                _set_fields(submsg, element, setters, header_auto, time_now)
                value[index] = submsg
        setattr(msg, name, value)


def populate_message(msg_class: type, values: dict, expand_header_auto: bool = True,
                     expand_time_now: bool = True) -> tuple[Any, list]:
    """
    Build a message of ``msg_class`` from ``values``; return it and its time setters.

    :raises ValueError: ``Failed to populate field: <reason>`` (ros2cli's message).
    """
    msg = msg_class()
    try:
        setters = set_message_fields(msg, values, expand_header_auto, expand_time_now)
    except Exception as error:  # any conversion error comes from the user's input
        raise ValueError(f'Failed to populate field: {error}') from error
    return msg, setters


# --- message -> YAML ------------------------------------------------------------------------

class _MessageDumper(yaml.Dumper):
    """yaml.Dumper that writes OrderedDicts as plain mappings in insertion order."""


def _represent_ordereddict(dumper: yaml.Dumper, data: OrderedDict) -> yaml.Node:
    items = [(dumper.represent_data(k), dumper.represent_data(v)) for k, v in data.items()]
    return yaml.nodes.MappingNode('tag:yaml.org,2002:map', items)


_MessageDumper.add_representer(OrderedDict, _represent_ordereddict)


def _interface_type_name(value_type: Any) -> str:
    if isinstance(value_type, BasicType):
        return value_type.typename
    if isinstance(value_type, AbstractString):
        return 'string'
    if isinstance(value_type, AbstractWString):
        return 'wstring'
    if isinstance(value_type, NamespacedType):
        return '/'.join(value_type.namespaced_name())
    return 'unknown'


def _abbreviate_array(value: Any, field_type: Any) -> str:
    name = _interface_type_name(field_type.value_type)
    if isinstance(field_type, Array):
        return f'<array type: {name}[{field_type.size}]>'
    if isinstance(field_type, BoundedSequence):
        return f'<sequence type: {name}[{field_type.maximum_size}], length: {len(value)}>'
    if isinstance(field_type, UnboundedSequence):
        return f'<sequence type: {name}, length: {len(value)}>'
    return 'unknown'


def message_to_ordereddict(msg: Any, truncate_length: Optional[int] = None,
                           no_arr: bool = False, no_str: bool = False) -> OrderedDict:
    """Return the fields of ``msg`` as an OrderedDict in .msg order (see message_to_yaml)."""
    fields = OrderedDict()
    for name, field_type in zip(msg.get_fields_and_field_types().keys(), msg.SLOT_TYPES):
        fields[name] = _convert(getattr(msg, name, None), field_type, truncate_length,
                                no_arr, no_str)
    return fields


def _convert(value: Any, field_type: Any, truncate_length: Optional[int], no_arr: bool,
             no_str: bool) -> Any:
    if isinstance(value, bytes):
        cut = truncate_length is not None and len(value) > truncate_length
        text = ''.join(chr(c) for c in (value[:truncate_length] if cut else value))
        return text + '...' if cut else text
    if isinstance(value, str):
        if no_str:
            return f'<string length: <{len(value)}>>'
        if truncate_length is not None and len(value) > truncate_length:
            return value[:truncate_length] + '...'
        return value
    if isinstance(value, (list, tuple, array.array)) or _is_numpy(value, 'ndarray'):
        if no_arr and field_type is not None:
            return _abbreviate_array(value, field_type)
        cut = truncate_length is not None and len(value) > truncate_length
        items = [_convert(v, None, truncate_length, no_arr, no_str)
                 for v in (value[:truncate_length] if cut else value)]
        if cut:
            items.append('...')
        return tuple(items) if isinstance(value, tuple) else items
    if isinstance(value, dict):
        return type(value)((_convert(k, None, None, False, False),
                            _convert(v, None, truncate_length, no_arr, no_str))
                           for k, v in value.items())
    if _is_numpy(value, 'number'):
        return value.item()
    if isinstance(value, (bool, float, int)) or value is None:
        return value
    # Neither a collection nor a primitive: a nested message.
    return message_to_ordereddict(value, truncate_length, no_arr, no_str)


def message_to_yaml(msg: Any, truncate_length: Optional[int] = None, no_arr: bool = False,
                    no_str: bool = False, flow_style: bool = False) -> str:
    """
    Return ``msg`` as YAML, the way ``ros2 topic echo`` prints it.

    Fields come in .msg order, nested messages as indented blocks; a sequence, byte string or
    string longer than ``truncate_length`` is cut to that length and a trailing ``'...'``.

    :param no_arr: print arrays as ``<sequence type: T, length: N>``.
    :param no_str: print strings as ``<string length: <N>>``.
    :param flow_style: one-line flow style instead of block style.
    """
    return yaml.dump(message_to_ordereddict(msg, truncate_length, no_arr, no_str),
                     Dumper=_MessageDumper, allow_unicode=True, width=sys.maxsize,
                     default_flow_style=flow_style)


def format_echo(msg: Any, truncate_length: Optional[int] = DEFAULT_TRUNCATE_LENGTH,
                no_arr: bool = False, no_str: bool = False, flow_style: bool = False) -> str:
    """Return one message as ``ros2 topic echo`` prints it: YAML, then a ``---`` line."""
    return message_to_yaml(msg, truncate_length, no_arr, no_str, flow_style) + '---'


# --- graph helpers --------------------------------------------------------------------------

def choose_qos_policies(offers: Sequence[tuple[bool, bool]]) -> tuple[bool, bool, list[str]]:
    """
    Choose a subscriber's reliability and durability from what every publisher offers.

    :param offers: one ``(reliable, transient_local)`` pair per publisher of the topic.
    :returns: ``(reliable, transient_local, notes)``: reliable (resp. transient local) when
        every publisher offers it, so a latched map echoes; best effort (resp. volatile) when
        only some do, with a note, as ros2cli prints; rclpy's default (reliable, volatile)
        when nothing publishes yet.
    """
    if not offers:
        return True, False, []
    notes = []
    reliable_count = sum(1 for reliable, _ in offers if reliable)
    transient_count = sum(1 for _, transient in offers if transient)
    reliable = reliable_count == len(offers)
    if not reliable and reliable_count:
        notes.append('Some, but not all, publishers are offering QoSReliabilityPolicy.RELIABLE. '
                     'Falling back to QoSReliabilityPolicy.BEST_EFFORT as it will connect to '
                     'all publishers')
    transient = transient_count == len(offers)
    if not transient and transient_count:
        notes.append('Some, but not all, publishers are offering '
                     'QoSDurabilityPolicy.TRANSIENT_LOCAL. Falling back to '
                     'QoSDurabilityPolicy.VOLATILE as it will connect to all publishers')
    return reliable, transient, notes


def is_hidden_name(name: str) -> bool:
    """Return whether a ROS name has a component starting with ``_`` (hidden)."""
    return any(part.startswith('_') for part in name.split('/'))


def topic_list_lines(names_and_types: Iterable[tuple[str, Sequence[str]]],
                     show_types: bool = False, include_hidden: bool = False) -> list[str]:
    """Return ``ros2 topic list``'s lines: sorted names, with ``[type, ...]`` when asked."""
    lines = []
    for name, types in sorted(names_and_types):
        if not include_hidden and is_hidden_name(name):
            continue
        lines.append(f"{name} [{', '.join(types)}]" if show_types else name)
    return lines


def goal_status_name(status: int) -> str:
    """Return the name ros2cli prints for an action_msgs/GoalStatus value (UNKNOWN if none)."""
    try:
        return GoalStatus(status).name
    except ValueError:
        return GoalStatus.UNKNOWN.name
