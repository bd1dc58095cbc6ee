"""
The graph description (config/graph.yaml): which nodes make up ESNI and how to start them.

Pure data and file handling: ``./esni up`` (esni_bringup.supervisor) and the ROS 2 launch
file both read it, so the graph is described once.
"""

from dataclasses import dataclass, field
import importlib.resources
import pathlib
from typing import Optional, Union

import yaml


@dataclass(frozen=True)
class NodeSpec:
    """One node of the graph."""

    name: str
    package: str
    executable: str
    params: str = ''           # params file relative to the package's share directory
    namespace: str = ''
    services: tuple[str, ...] = ()  # ready when these services exist ...
    actions: tuple[str, ...] = ()   # ... these action servers ...
    topics: tuple[str, ...] = ()    # ... and these topics have a publisher


@dataclass(frozen=True)
class Graph:
    """The nodes of ESNI, in start order."""

    nodes: tuple[NodeSpec, ...]
    source: str = ''
    extra: dict = field(default_factory=dict)

    def node(self, name: str) -> NodeSpec:
        """
        Return the node called ``name``.

        :raises KeyError: naming the node and the known ones.
        """
        for spec in self.nodes:
            if spec.name == name:
                return spec
        raise KeyError(f'no node {name!r} in {self.source} (nodes: '
                       f'{", ".join(s.name for s in self.nodes)})')


def default_graph_path() -> pathlib.Path:
    """Return config/graph.yaml, from the install space or the source tree."""
    try:
        from ament_index_python.packages import get_package_share_directory
        installed = pathlib.Path(get_package_share_directory('esni_bringup')) / 'config'
        if (installed / 'graph.yaml').exists():
            return installed / 'graph.yaml'
    except (ImportError, LookupError):
        pass
    return pathlib.Path(str(importlib.resources.files('esni_bringup'))).parent / 'config' / \
        'graph.yaml'


def load_graph(path: Union[str, pathlib.Path, None] = None) -> Graph:
    """
    Load and check a graph description.

    :raises ValueError: naming the file, the node and the bad field.
    """
    path = pathlib.Path(path) if path else default_graph_path()
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as error:
        raise ValueError(f'cannot read graph description {path}: {error}') from None
    if not isinstance(data, dict) or not isinstance(data.get('nodes'), list):
        raise ValueError(f'{path}: expected a mapping with a `nodes` list')
    nodes = []
    for index, entry in enumerate(data['nodes']):
        if not isinstance(entry, dict):
            raise ValueError(f'{path}: node #{index + 1} is not a mapping')
        for key in ('name', 'package', 'executable'):
            if not isinstance(entry.get(key), str) or not entry[key]:
                raise ValueError(f'{path}: node #{index + 1} needs a `{key}` string')
        ready = entry.get('ready') or {}
        nodes.append(NodeSpec(
            name=entry['name'], package=entry['package'], executable=entry['executable'],
            params=str(entry.get('params') or ''), namespace=str(entry.get('namespace') or ''),
            services=tuple(ready.get('services') or ()), actions=tuple(ready.get('actions') or ()),
            topics=tuple(ready.get('topics') or ())))
    names = [spec.name for spec in nodes]
    duplicates = sorted({name for name in names if names.count(name) > 1})
    if duplicates:
        raise ValueError(f'{path}: node names must be unique; repeated: {", ".join(duplicates)}')
    return Graph(tuple(nodes), str(path))


def ros_arguments(spec: NodeSpec, share_dir: Optional[pathlib.Path],
                  extra_params_files: tuple[str, ...] = (),
                  overrides: Optional[dict] = None) -> list[str]:
    """
    Return the ``--ros-args`` arguments that start ``spec``.

    Later params files win over earlier ones, and ``-p`` overrides over both, as in ROS 2.
    """
    args = ['--ros-args', '-r', f'__node:={spec.name}']
    if spec.namespace:
        args += ['-r', f'__ns:={spec.namespace}']
    if spec.params and share_dir is not None:
        args += ['--params-file', str(share_dir / spec.params)]
    for params_file in extra_params_files:
        args += ['--params-file', str(params_file)]
    for name, value in (overrides or {}).items():
        args += ['-p', f'{name}:={value}']
    return args
