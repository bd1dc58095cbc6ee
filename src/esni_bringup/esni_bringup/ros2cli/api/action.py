"""
Logic of ``ros2 action list|info``: a ``Graph``'s actions, their clients and servers.

Mirrors ros2cli's (Jazzy) ``ros2action/api/__init__.py`` (``get_action_clients_and_servers``,
``get_action_names_and_types``) and ``ros2action/verb/list.py`` and ``info.py``:

- ``list``: the actions sorted, ``name [type, ...]`` with ``-t``, ``-c`` the count;
- ``info``: ``Action: NAME`` as typed, then ``Action clients: N`` and ``Action servers: N``,
  each followed by the nodes' full names four spaces in (``[type, ...]`` after each with
  ``-t``; no names with ``-c``). The nodes are found by the expanded name (``/`` + a relative
  name), every node counted, hidden ones too.
"""

from esni_bringup.ros2cli import api
from esni_bringup.ros2cli.api.graph import Graph, NamesAndTypes


def list_lines(actions: NamesAndTypes, show_types: bool = False,
               count: bool = False) -> list[str]:
    """Return ``ros2 action list``'s lines."""
    lines = api.topic_list_lines(actions, show_types, include_hidden=True)
    return [str(len(lines))] if count else lines


def clients_and_servers(graph: Graph, expanded_name: str) -> tuple[NamesAndTypes, NamesAndTypes]:
    """Return the (node full name, types) of the action's clients and of its servers."""
    clients, servers = [], []
    for node in graph.nodes:
        clients += [(node.full_name, types) for name, types in node.action_clients
                    if name == expanded_name]
        servers += [(node.full_name, types) for name, types in node.action_servers
                    if name == expanded_name]
    return clients, servers


def _node_lines(nodes: NamesAndTypes, show_types: bool) -> list[str]:
    return [f"    {name} [{', '.join(types)}]" if show_types else f'    {name}'
            for name, types in nodes]


def info_lines(graph: Graph, action_name: str, expanded_name: str, show_types: bool = False,
               count: bool = False) -> list[str]:
    """
    Return ``ros2 action info``'s lines.

    :param action_name: the name as typed (printed after ``Action:``).
    :param expanded_name: the fully qualified name the nodes are matched with.
    """
    clients, servers = clients_and_servers(graph, expanded_name)
    lines = [f'Action: {action_name}', f'Action clients: {len(clients)}']
    if not count:
        lines += _node_lines(clients, show_types)
    lines.append(f'Action servers: {len(servers)}')
    if not count:
        lines += _node_lines(servers, show_types)
    return lines
