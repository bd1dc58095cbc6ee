"""
The logic of ``ros2 param``: value guessing, output lines, dump and parameter files.

Mirrors ros2cli's (Jazzy) ``ros2param/ros2param/api/__init__.py`` and
``ros2param/ros2param/verb/{list,get,set,describe,dump,load,delete}.py``, with the value
guessing of ``rclpy.parameter.get_parameter_value`` (which Jazzy's ``set`` calls) and the file
reading of ``rclpy.parameter.parameter_dict_from_yaml_file`` (which Jazzy's ``load`` calls).
Everything here is plain data: a ``Value`` is a ``ParameterType`` (its kind) and a Python value, a
descriptor or a ParameterValue is the mapping ``api.message_to_ordereddict`` makes of the
message. No rclpy: the verb module ``esni_bringup.ros2cli.param`` does the service calls.

The rules, ros2param's unless said otherwise:

- **set's VALUE** is loaded as YAML: a bool, an integer or a float is that type; a list whose
  items are all bools, all integers or all floats or all strings is an array of that type
  (``[]`` is a bool array; bools count as integers, integers not as floats); a YAML string
  is that string (``'"5"'`` is the string ``5``); anything else is the text itself. Where
  rclpy differs: text YAML cannot scan (``a: b: c``) is the text (rclpy catches only parser
  errors and raises); a mapping, a date, null or an integer beyond int64 is the text (rclpy
  stores the object and its message raises).
- **get** prints ``<Type> value is: V`` (``values are`` for arrays), or V alone with
  ``--hide-type``; V is the ParameterValue field as Python prints it: integer and double
  arrays as ``array('q', [1, 2])`` and ``array('d', [1.0, 2.0])``, byte arrays as a list of
  bytes (``[b'a']``), bool and string arrays as lists; a parameter the node does not
  have: ``Parameter not set``.
- **describe** prints ``Parameter name:``, ``  Type:``, ``  Description:`` (when there is one),
  then always ``  Constraints:`` with ``    Read only: true``, the first range's
  ``    Min value:``/``    Max value:`` (and ``    Step:`` when not 0) and
  ``    Additional constraints:`` when the descriptor has them.
- **dump** prints ``{/ns/node: {ros__parameters: {...}}}`` as block YAML with sorted keys,
  names cut at their dots into nested mappings: the form ``--params-file`` reads again.
- **load** takes the file's block of the node (``/ns/node``, or ``ns/node``) and, with
  ``--use-wildcard``, the ``/**`` block before it (so the node's own values win); each must
  be a mapping with ``ros__parameters``, nested mappings naming ``outer.inner``. Where we
  differ: values keep their YAML types, as rcl's ``--params-file`` keeps them (Jazzy passes
  ``str(value)`` through the guessing again, so a string ``'5'`` from a dump came back an
  integer), and only those two blocks are loaded (Jazzy's ``load`` sets every node's block
  of the file on the node). A file with neither block is refused, naming the blocks it has.
- **set, load and delete** print each result: ``Set parameter successful``, ``Setting
  parameter failed``, ``Set parameter NAME successful|failed``, ``Deleted parameter
  successfully``, ``Deleting parameter failed``, each followed by ``: <reason>`` when the node
  gave one; failures go to stderr.
"""

import array
from dataclasses import dataclass
import enum
import re
from typing import Any, Iterable, Mapping, Optional, Sequence

import yaml

PARAMETER_SEPARATOR = '.'
WILDCARD_NODE = '/**'
PARAMETERS_KEY = 'ros__parameters'
INT64 = (-2 ** 63, 2 ** 63 - 1)

NODE_NOT_FOUND = 'Node not found'
PARAMETER_NOT_SET = 'Parameter not set'
SERVICE_TIMED_OUT = 'Wait for service timed out'


class ParameterType(enum.IntEnum):
    """rcl_interfaces/msg/ParameterType."""

    NOT_SET = 0
    BOOL = 1
    INTEGER = 2
    DOUBLE = 3
    STRING = 4
    BYTE_ARRAY = 5
    BOOL_ARRAY = 6
    INTEGER_ARRAY = 7
    DOUBLE_ARRAY = 8
    STRING_ARRAY = 9


# The rcl_interfaces/msg/ParameterValue field that holds a value of each type.
VALUE_FIELDS = {
    ParameterType.BOOL: 'bool_value', ParameterType.INTEGER: 'integer_value',
    ParameterType.DOUBLE: 'double_value', ParameterType.STRING: 'string_value',
    ParameterType.BYTE_ARRAY: 'byte_array_value', ParameterType.BOOL_ARRAY: 'bool_array_value',
    ParameterType.INTEGER_ARRAY: 'integer_array_value',
    ParameterType.DOUBLE_ARRAY: 'double_array_value',
    ParameterType.STRING_ARRAY: 'string_array_value',
}
# ros2param's get_parameter_type_string.
TYPE_NAMES = {
    ParameterType.BOOL: 'boolean', ParameterType.INTEGER: 'integer',
    ParameterType.DOUBLE: 'double', ParameterType.STRING: 'string',
    ParameterType.BYTE_ARRAY: 'byte array', ParameterType.BOOL_ARRAY: 'boolean array',
    ParameterType.INTEGER_ARRAY: 'integer array', ParameterType.DOUBLE_ARRAY: 'double array',
    ParameterType.STRING_ARRAY: 'string array', ParameterType.NOT_SET: 'not set',
}
# ros2param get's labels.
_GET_LABELS = {
    ParameterType.BOOL: 'Boolean value is:', ParameterType.INTEGER: 'Integer value is:',
    ParameterType.DOUBLE: 'Double value is:', ParameterType.STRING: 'String value is:',
    ParameterType.BYTE_ARRAY: 'Byte values are:', ParameterType.BOOL_ARRAY: 'Boolean values are:',
    ParameterType.INTEGER_ARRAY: 'Integer values are:',
    ParameterType.DOUBLE_ARRAY: 'Double values are:',
    ParameterType.STRING_ARRAY: 'String values are:',
    ParameterType.NOT_SET: 'Parameter not set.',
}
# The array.array typecode of the ParameterValue fields rclpy holds as arrays (get prints them).
_ARRAY_TYPECODES = {ParameterType.INTEGER_ARRAY: 'q', ParameterType.DOUBLE_ARRAY: 'd'}
# (success, failure) text of each verb that sets parameters; ``{name}`` is the parameter.
_RESULT_TEXTS = {
    'set': ('Set parameter successful', 'Setting parameter failed'),
    'load': ('Set parameter {name} successful', 'Set parameter {name} failed'),
    'delete': ('Deleted parameter successfully', 'Deleting parameter failed'),
}


@dataclass(frozen=True)
class Value:
    """A parameter value: its type and the Python value (a list for arrays, None unset)."""

    kind: ParameterType
    value: Any = None


# --- values ---------------------------------------------------------------------------------

def typed_value(value: Any) -> Value:
    """
    Return the parameter value a Python (YAML-loaded) value is, by ros2param's type rules.

    :raises ValueError: for a value no parameter type holds (a mixed list, a mapping, None,
        an integer beyond int64).
    """
    if isinstance(value, bool):
        return Value(ParameterType.BOOL, value)
    if isinstance(value, int):
        if not INT64[0] <= value <= INT64[1]:
            raise ValueError(f'{value} is beyond the 64-bit integer range')
        return Value(ParameterType.INTEGER, value)
    if isinstance(value, float):
        return Value(ParameterType.DOUBLE, value)
    if isinstance(value, str):
        return Value(ParameterType.STRING, value)
    if isinstance(value, (list, tuple)):
        items = list(value)
        if all(isinstance(item, bool) for item in items):
            return Value(ParameterType.BOOL_ARRAY, items)
        if all(isinstance(item, int) for item in items):
            for item in items:
                typed_value(item)  # the range check
            return Value(ParameterType.INTEGER_ARRAY, [int(item) for item in items])
        if all(isinstance(item, float) for item in items):
            return Value(ParameterType.DOUBLE_ARRAY, items)
        if all(isinstance(item, str) for item in items):
            return Value(ParameterType.STRING_ARRAY, items)
        raise ValueError(f'{value!r} mixes types: a parameter array has items of one type')
    raise ValueError(f'{value!r} is not a parameter value (a bool, an integer, a float, a '
                     'string or a list of one of them)')


def parse_value(text: str) -> Value:
    """Return the value ``ros2 param set`` gives a parameter for ``text`` (module docstring)."""
    try:
        loaded = yaml.safe_load(text)
    except yaml.YAMLError:
        return Value(ParameterType.STRING, text)
    try:
        return typed_value(loaded)
    except ValueError:
        return Value(ParameterType.STRING, text)


def value_of(fields: Mapping[str, Any]) -> Value:
    """
    Return the value of an rcl_interfaces/ParameterValue given as a mapping of its fields.

    :raises ValueError: for a type that is not a ParameterType.
    """
    try:
        kind = ParameterType(fields['type'])
    except ValueError:
        raise ValueError(f"Unknown parameter type '{fields['type']}'") from None
    if kind is ParameterType.NOT_SET:
        return Value(kind)
    value = fields[VALUE_FIELDS[kind]]
    return Value(kind, list(value) if kind >= ParameterType.BYTE_ARRAY else value)


def value_fields(value: Value) -> dict[str, Any]:
    """Return the fields of the rcl_interfaces/ParameterValue of ``value`` (type and value)."""
    if value.kind is ParameterType.NOT_SET:
        return {'type': int(value.kind)}
    return {'type': int(value.kind), VALUE_FIELDS[value.kind]: value.value}


def get_line(value: Value, hide_type: bool = False) -> str:
    """Return the line ``ros2 param get`` prints for ``value``."""
    shown = value.value
    if value.kind in _ARRAY_TYPECODES:
        shown = array.array(_ARRAY_TYPECODES[value.kind], shown)
    if hide_type:
        return str(shown)
    label = _GET_LABELS[value.kind]
    return label if shown is None else f'{label} {shown}'


# --- list and describe ----------------------------------------------------------------------

def absolute_node_name(name: Optional[str]) -> Optional[str]:
    """Return ``name`` with a leading slash (ros2node's get_absolute_node_name)."""
    if not name:
        return None
    return name if name.startswith('/') else '/' + name


def filter_names(names: Iterable[str], pattern: Optional[str]) -> list[str]:
    """
    Return ``names`` sorted, only those ``pattern`` matches at their start when given.

    :raises ValueError: for a pattern that is not a regular expression.
    """
    names = sorted(names)
    if pattern is None:
        return names
    try:
        regex = re.compile(pattern)
    except re.error as error:
        raise ValueError(f"Invalid --filter regular expression '{pattern}': {error}") from None
    return [name for name in names if regex.match(name)]


def list_lines(names: Sequence[str], types: Optional[Mapping[str, int]] = None) -> list[str]:
    """Return a node's lines of ``ros2 param list``: ``  name``, ``  name (type: T)``."""
    if types is None:
        return [f'  {name}' for name in names]
    return [f'  {name} (type: {TYPE_NAMES[ParameterType(types[name])]})' for name in names]


def describe_lines(descriptor: Mapping[str, Any]) -> list[str]:
    """
    Return ``ros2 param describe``'s lines for one descriptor.

    :param descriptor: the fields of an rcl_interfaces/ParameterDescriptor (ranges as lists
        of mappings with from_value, to_value and step).
    """
    lines = [f"Parameter name: {descriptor['name']}",
             f"  Type: {TYPE_NAMES[ParameterType(descriptor['type'])]}"]
    if descriptor['description']:
        lines.append(f"  Description: {descriptor['description']}")
    lines.append('  Constraints:')
    if descriptor['read_only']:
        lines.append('    Read only: true')
    ranges = [*descriptor['floating_point_range'], *descriptor['integer_range']]
    if ranges:
        lines.append(f"    Min value: {ranges[0]['from_value']}")
        lines.append(f"    Max value: {ranges[0]['to_value']}")
        if ranges[0]['step']:
            lines.append(f"    Step: {ranges[0]['step']}")
    if descriptor['additional_constraints']:
        lines.append(f"    Additional constraints: {descriptor['additional_constraints']}")
    return lines


def result_line(verb: str, successful: bool, reason: str, name: str = '',
                prefixed: bool = False) -> str:
    """
    Return the line ``set``, ``load`` or ``delete`` prints for one result.

    :param prefixed: start with ``NAME: `` (one line of several names).
    """
    text = _RESULT_TEXTS[verb][0 if successful else 1].format(name=name)
    if reason:
        text += ': ' + reason
    return f'{name}: {text}' if prefixed else text


def service_error(node_name: str, error: Any, service: str = '') -> str:
    """Return ros2param's text for a failed call: ``Exception while calling ... service``."""
    which = f'{service} service' if service else 'service'
    return f"Exception while calling {which} of node '{node_name}': {error}"


def services_timed_out(node_name: str) -> str:
    """Return list's and dump's text for a node whose parameter services did not appear."""
    return f'Wait for service timed out waiting for parameter services for node {node_name}'


# --- dump and load --------------------------------------------------------------------------

def dump_document(node_name: str, values: Mapping[str, Any]) -> dict:
    """
    Return ``{node_name: {ros__parameters: {...}}}``, dotted names as nested mappings.

    :param values: parameter name -> Python value (None for one not set).
    :raises ValueError: when a name is both a value and a group (``a`` and ``a.b``).
    """
    parameters: dict = {}
    for name in sorted(values):
        *groups, last = name.split(PARAMETER_SEPARATOR)
        level = parameters
        for group in groups:
            level = level.setdefault(group, {})
            if not isinstance(level, dict):
                raise ValueError(f"Parameter '{name}' is inside '{group}', which has a value")
        if isinstance(level.get(last), dict):
            raise ValueError(f"Parameter '{name}' has a value and parameters inside it")
        level[last] = values[name]
    return {node_name: {PARAMETERS_KEY: parameters}}


def dump_yaml(node_name: str, values: Mapping[str, Any]) -> str:
    """Return what ``ros2 param dump`` prints (``print`` adds one more newline)."""
    return yaml.dump(dump_document(node_name, values), default_flow_style=False)


def _flatten(prefix: str, parameters: Mapping, out: dict) -> None:
    for key, value in parameters.items():
        name = f'{prefix}{key}'
        if isinstance(value, dict):
            _flatten(name + PARAMETER_SEPARATOR, value, out)
            continue
        try:
            out[name] = typed_value(value)
        except ValueError as error:
            raise ValueError(f'Parameter {name}: {error}') from None


def load_parameters(document: Any, node_name: str,
                    use_wildcard: bool = False) -> dict[str, Value]:
    """
    Return the parameters a loaded parameter file gives ``node_name`` (module docstring).

    :param document: the file's YAML, loaded.
    :param node_name: the node's full name, ``/ns/name``.
    :raises ValueError: for a file that is no parameter file or has no block of the node.
    """
    if not isinstance(document, dict):
        raise ValueError('YAML file is not a valid ROS parameter file: it is not a mapping '
                         'of node names')
    keys = [WILDCARD_NODE] if use_wildcard and WILDCARD_NODE in document else []
    keys += [key for key in (node_name, node_name.lstrip('/')) if key in document]
    if not keys:
        raise ValueError(f'Param file does not contain parameters for {node_name}, only for '
                         f'nodes: {", ".join(map(str, document)) or "none"}')
    parameters: dict[str, Value] = {}
    for key in keys:
        block = document[key]
        if not isinstance(block, dict) or not isinstance(block.get(PARAMETERS_KEY), dict):
            raise ValueError(f'YAML file is not a valid ROS parameter file for node {key}')
        _flatten('', block[PARAMETERS_KEY], parameters)
    return parameters


def read_parameter_file(path: str, node_name: str,
                        use_wildcard: bool = False) -> dict[str, Value]:
    """
    Read a parameter file (``--params-file``'s form) for ``node_name``.

    :raises ValueError: naming the file, for one that cannot be read or parsed, or see
        ``load_parameters``.
    """
    try:
        with open(path) as stream:
            document = yaml.safe_load(stream)
    except (OSError, yaml.YAMLError) as error:
        raise ValueError(f"Cannot read parameter file '{path}': {error}") from None
    return load_parameters(document, node_name, use_wildcard)
