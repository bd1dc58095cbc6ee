"""
Logic of ``ros2 service list|type|find|call``: a ``Graph``'s services, service classes.

Mirrors ros2cli's (Jazzy) ``ros2service/api/__init__.py`` (``get_service_names_and_types``
with the hidden filter) and ``ros2service/verb/list.py``, ``type.py``, ``find.py`` and
``call.py``:

- ``list``: the services sorted, ``name [type, ...]`` with ``-t``; hidden names (a component
  starting with ``_``, as the services of an action) only with ``--include-hidden-services``;
- ``type``: the first type of the service; nothing and exit code 1 for an unknown one;
- ``find``: the services whose types include the one given;
- ``call``: the type resolved as ros2service does (``pkg/Type`` means ``pkg/srv/Type``), the
  request filled from YAML, then ``requester: making request: <repr>`` and
  ``response:`` with the response's repr, each followed by an empty line.
"""

from typing import Any, Optional

from esni_bringup.ros2cli import api
from esni_bringup.ros2cli.api.graph import NamesAndTypes
import yaml

INVALID_TYPE = 'The passed service type is invalid'
NOT_A_SERVICE = 'The passed type is not a service'
WAITING = 'waiting for service to become available...'


def visible(services: NamesAndTypes, include_hidden: bool = False) -> NamesAndTypes:
    """Return the services, hidden ones only if asked."""
    return [(name, types) for name, types in services
            if include_hidden or not api.is_hidden_name(name)]


def list_lines(services: NamesAndTypes, show_types: bool = False, include_hidden: bool = False,
               count: bool = False) -> list[str]:
    """Return ``ros2 service list``'s lines (``-t``, ``--include-hidden-services``, ``-c``)."""
    lines = api.topic_list_lines(services, show_types, include_hidden)
    return [str(len(lines))] if count else lines


def service_type(services: NamesAndTypes, service_name: str,
                 include_hidden: bool = False) -> Optional[str]:
    """Return the (first) type of ``service_name``, or None when the graph does not have it."""
    return next((types[0] for name, types in visible(services, include_hidden)
                 if name == service_name and types), None)


def find_lines(services: NamesAndTypes, type_name: str, include_hidden: bool = False,
               count: bool = False) -> list[str]:
    """Return ``ros2 service find TYPE``'s lines: the services of that type (``-c``: count)."""
    lines = [name for name, types in visible(services, include_hidden) if type_name in types]
    return [str(len(lines))] if count else lines


def service_class(identifier: str) -> type:
    """
    Import a service class from ``pkg/Type`` or ``pkg/kind/Type`` (``srv`` when left out).

    :raises ValueError: ``INVALID_TYPE`` when nothing imports, ``NOT_A_SERVICE`` when what
        imports has no Request and Response.
    """
    parts = identifier.split('/')
    try:
        srv_class = api.import_interface(identifier, parts[1] if len(parts) == 3 else 'srv')
    except ValueError:
        raise ValueError(INVALID_TYPE) from None
    if not (hasattr(srv_class, 'Request') and hasattr(srv_class, 'Response')):
        raise ValueError(NOT_A_SERVICE)
    return srv_class


def make_request(srv_class: type, values_text: str) -> Any:
    """
    Return a request of ``srv_class`` filled from the YAML values.

    :raises ValueError: ``Failed to populate field: <reason>`` (invalid YAML included).
    """
    try:
        values = yaml.safe_load(values_text)
    except yaml.YAMLError as error:
        raise ValueError(f'Failed to populate field: {error}'.replace('\n', ' ')) from error
    request, _ = api.populate_message(srv_class.Request, values, expand_header_auto=False,
                                      expand_time_now=False)
    return request


def request_text(request: Any) -> str:
    """Return the request line ros2service prints before each call (then an empty line)."""
    return 'requester: making request: %r\n' % request


def response_text(response: Any) -> str:
    """Return the response block ros2service prints (then an empty line)."""
    return 'response:\n%r\n' % response
