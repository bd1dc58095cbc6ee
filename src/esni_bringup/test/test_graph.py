"""The graph description loads, is checked, and names executables the workspace installs."""

import pathlib
import re

from esni_bringup.graph import load_graph, NodeSpec, ros_arguments
import pytest

SRC = pathlib.Path(__file__).resolve().parents[2]
SHIPPED = pathlib.Path(__file__).resolve().parents[1] / 'config' / 'graph.yaml'


def test_shipped_graph_lists_the_seven_nodes_in_start_order():
    graph = load_graph(SHIPPED)
    assert [spec.name for spec in graph.nodes] == ['sim', 'explorer', 'segmentation',
                                                   'navigator', 'commander', 'speech', 'web']
    assert '/esni/sim/move' in graph.node('sim').services
    assert graph.node('navigator').actions == ('/esni/navigate',)


@pytest.mark.parametrize('spec', load_graph(SHIPPED).nodes, ids=lambda spec: spec.name)
def test_every_node_is_a_console_script_of_its_package(spec):
    setup_py = (SRC / spec.package / 'setup.py').read_text()
    assert re.search(rf"'{spec.executable} = ", setup_py), \
        f'{spec.package}/setup.py does not install {spec.executable}'
    assert (SRC / spec.package / spec.params).is_file(), f'missing {spec.package}/{spec.params}'


def test_unknown_node_names_the_known_ones():
    with pytest.raises(KeyError, match='no node .planner.*nodes: sim, explorer'):
        load_graph(SHIPPED).node('planner')


@pytest.mark.parametrize('text, message', [
    ('nodes: 3', 'expected a mapping with a `nodes` list'),
    ('nodes: [{name: a, package: p}]', 'node #1 needs a `executable` string'),
    ('nodes: [7]', 'node #1 is not a mapping'),
    ('nodes: [{name: a, package: p, executable: e}, {name: a, package: q, executable: f}]',
     'node names must be unique; repeated: a'),
    ('nodes: [', 'cannot read graph description'),
])
def test_bad_graph_files_are_refused_with_the_reason(tmp_path, text, message):
    path = tmp_path / 'graph.yaml'
    path.write_text(text)
    with pytest.raises(ValueError, match=re.escape(message)):
        load_graph(path)


def test_missing_graph_file_names_it(tmp_path):
    with pytest.raises(ValueError, match='cannot read graph description .*nope.yaml'):
        load_graph(tmp_path / 'nope.yaml')


def test_ros_arguments_order_params_then_overrides():
    spec = NodeSpec(name='sim', package='esni_sim', executable='sim_node',
                    params='config/sim.yaml', namespace='robot1')
    args = ros_arguments(spec, pathlib.Path('/share/esni_sim'), ('/tmp/extra.yaml',),
                         {'home': 'flat'})
    assert args == ['--ros-args', '-r', '__node:=sim', '-r', '__ns:=robot1',
                    '--params-file', '/share/esni_sim/config/sim.yaml',
                    '--params-file', '/tmp/extra.yaml', '-p', 'home:=flat']


def test_the_changing_home_params_file_names_real_parameters():
    """Every key of config/changing_home.yaml is a parameter its node declares."""
    import pathlib

    from esni_commander.commander_node import PARAMETERS as COMMANDER
    from esni_sim.sim_node import PARAMETERS as SIM
    import yaml
    path = pathlib.Path(__file__).resolve().parent.parent / 'config' / 'changing_home.yaml'
    document = yaml.safe_load(path.read_text())

    def keys(tree, prefix=''):
        for key, value in tree.items():
            if isinstance(value, dict):
                yield from keys(value, f'{prefix}{key}.')
            else:
                yield f'{prefix}{key}'

    declared = {'sim': {p.name for p in SIM}, 'commander': {p.name for p in COMMANDER}}
    for node, section in document.items():
        assert set(keys(section['ros__parameters'])) <= declared[node], node
    assert document['sim']['ros__parameters']['changes']['enabled'] is True
