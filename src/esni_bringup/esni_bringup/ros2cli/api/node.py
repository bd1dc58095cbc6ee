"""
Logic of ``ros2 node list|info``: a ``Graph``'s nodes to output lines.

Mirrors ros2cli's (Jazzy) ``ros2node/api/__init__.py`` (``get_node_names``, ``has_duplicates``,
the hidden-name filter, ``INFO_NONUNIQUE_WARNING_TEMPLATE``) and ``ros2node/verb/list.py`` and
``info.py``:

- a node is hidden when its base name starts with ``_`` (rclpy's ``HIDDEN_NODE_PREFIX``, as
  the stand-in's own nodes are named); ``list -a`` and ``info --include-hidden`` see them;
- ``info`` prints the node's name, then six sections (Subscribers, Publishers, Service
  Servers, Service Clients, Action Servers, Action Clients) two spaces in, one
  ``name: type, ...`` line each four spaces in; a section without entries is one empty line
  (ros2node prints an empty argument list). Hidden names (a component starting with ``_``)
  are left out unless ``--include-hidden``: that is how the topics and services an action
  is made of (``/nav/_action/feedback``, ``/nav/_action/send_goal``) stay out of the topic
  and service sections;
- several nodes with the same full name: a warning on stderr (``list``: that some nodes
  share a name; ``info``: how many share the one asked for).
"""

from esni_bringup.ros2cli.api import is_hidden_name
from esni_bringup.ros2cli.api.graph import Graph, NamesAndTypes, NodeInfo

HIDDEN_NODE_PREFIX = '_'
INFO_NONUNIQUE_WARNING_TEMPLATE = (
    'There are {num_nodes} nodes in the graph with the exact name "{node_name}". '
    'You are seeing information about only one of them.')
LIST_DUPLICATES_WARNING = ('WARNING: Be aware that there are nodes in the graph that share an '
                           'exact name, which can have unintended side effects.')
INFO_SECTIONS = (
    ('Subscribers', 'subscribers'), ('Publishers', 'publishers'),
    ('Service Servers', 'service_servers'), ('Service Clients', 'service_clients'),
    ('Action Servers', 'action_servers'), ('Action Clients', 'action_clients'),
)


def is_hidden_node(node: NodeInfo) -> bool:
    """Return whether a node is hidden: its base name is empty or starts with ``_``."""
    return not node.name or node.name.startswith(HIDDEN_NODE_PREFIX)


def visible_nodes(graph: Graph, include_hidden: bool = False) -> list[NodeInfo]:
    """Return the graph's nodes (duplicates kept) that are not hidden, all of them if asked."""
    return [node for node in graph.nodes if include_hidden or not is_hidden_node(node)]


def node_names(graph: Graph, include_hidden: bool = False) -> list[str]:
    """Return the full names of the graph's nodes (duplicates kept), hidden ones if asked."""
    return [node.full_name for node in visible_nodes(graph, include_hidden)]


def has_duplicates(values: list[str]) -> bool:
    """Return whether a value occurs more than once."""
    return len(set(values)) < len(values)


def list_output(graph: Graph, include_hidden: bool = False,
                count: bool = False) -> tuple[list[str], list[str]]:
    """
    Return ``ros2 node list``'s (stdout lines, stderr lines).

    :param include_hidden: ``-a``: hidden nodes too.
    :param count: ``-c``: only the number of nodes.
    """
    names = node_names(graph, include_hidden)
    if count:
        return [str(len(names))], []
    names.sort()
    return names, [LIST_DUPLICATES_WARNING] if has_duplicates(names) else []


def _entries(names_and_types: NamesAndTypes, include_hidden: bool) -> list[str]:
    lines = [f"    {name}: {', '.join(types)}" for name, types in names_and_types
             if include_hidden or not is_hidden_name(name)]
    return lines or ['']


def info_lines(node: NodeInfo, include_hidden: bool = False) -> list[str]:
    """Return ``ros2 node info``'s lines for one node (see the module docstring)."""
    lines = [node.full_name]
    for title, attribute in INFO_SECTIONS:
        lines.append(f'  {title}:')
        lines += _entries(getattr(node, attribute), include_hidden)
    return lines


def info_output(graph: Graph, node_name: str,
                include_hidden: bool = False) -> tuple[list[str], list[str]]:
    """
    Return ``ros2 node info NODE``'s (stdout lines, stderr lines).

    :param node_name: the fully qualified name, as typed (``/navigator``).
    :raises ValueError: ``Unable to find node 'NODE'`` when no (visible) node has that name.
    """
    count = node_names(graph, include_hidden).count(node_name)
    warnings = [INFO_NONUNIQUE_WARNING_TEMPLATE.format(num_nodes=count, node_name=node_name)] \
        if count > 1 else []
    node = graph.node(node_name)
    if count == 0 or node is None:
        raise ValueError(f"Unable to find node '{node_name}'")
    return info_lines(node, include_hidden), warnings
