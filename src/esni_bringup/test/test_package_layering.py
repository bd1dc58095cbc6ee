"""
The workspace's dependencies point down only: package.xml files and imports alike.

Layers, bottom up: ``esni_core`` and ``esni_interfaces``; ``esni_ros``; the node packages
(sim, explorer, segmentation, navigator, language), each on the layers below only, so that
each node runs on a real robot without the simulator; ``esni_commander`` (also on the
language package, whose parser it runs); ``esni_eval`` (the only package that combines the
simulator with the nodes); ``esni_bringup`` on top. A new package must be added to
``ALLOWED`` with its place, or this test fails.
"""

import ast
import pathlib
import xml.etree.ElementTree as ElementTree

import pytest

SRC = pathlib.Path(__file__).resolve().parents[2]
BASE = {'esni_core', 'esni_interfaces', 'esni_ros'}
NODES = {'esni_sim', 'esni_explorer', 'esni_segmentation', 'esni_navigator', 'esni_language'}
ALLOWED = {
    'esni_core': set(),
    'esni_interfaces': set(),
    'esni_ros': {'esni_core', 'esni_interfaces'},
    **{node: BASE for node in NODES},
    'esni_commander': BASE | {'esni_language'},
    'esni_web': BASE,
    'esni_eval': BASE | NODES | {'esni_commander'},
    'esni_bringup': BASE | NODES | {'esni_commander', 'esni_eval', 'esni_web'},
}
DEPEND_TAGS = ('depend', 'build_depend', 'exec_depend', 'test_depend', 'buildtool_depend',
               'build_export_depend')


def packages() -> list[pathlib.Path]:
    return sorted(path.parent for path in SRC.glob('*/package.xml'))


def declared(package: pathlib.Path) -> set[str]:
    """Return the workspace packages that ``package.xml`` names, of any dependency kind."""
    root = ElementTree.parse(package / 'package.xml').getroot()
    names = {element.text.strip() for tag in DEPEND_TAGS for element in root.iter(tag)}
    return names & set(ALLOWED)


def imported(package: pathlib.Path, root: pathlib.Path = SRC) -> dict[str, set[str]]:
    """Return, per workspace package imported anywhere in ``package``, the files that do."""
    found: dict[str, set[str]] = {}
    for path in package.rglob('*.py'):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                modules = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                modules = [node.module]
            else:
                continue
            for module in modules:
                top = module.split('.')[0]
                if top in ALLOWED and top != package.name:
                    found.setdefault(top, set()).add(str(path.relative_to(root)))
    return found


def test_every_package_has_a_place_in_the_layers():
    names = {package.name for package in packages()}
    assert names <= set(ALLOWED), f'add {sorted(names - set(ALLOWED))} to ALLOWED'
    assert {'esni_core', 'esni_ros', 'esni_eval', 'esni_commander'} <= names


@pytest.mark.parametrize('package', packages(), ids=lambda path: path.name)
def test_package_xml_depends_only_downward(package):
    wrong = declared(package) - ALLOWED[package.name]
    assert not wrong, (f'{package.name}/package.xml depends on {sorted(wrong)}: sideways or '
                       f'upward (allowed: {sorted(ALLOWED[package.name])})')


@pytest.mark.parametrize('package', packages(), ids=lambda path: path.name)
def test_imports_are_declared_and_downward(package):
    uses = imported(package)
    upward = {name: files for name, files in uses.items() if name not in ALLOWED[package.name]}
    assert not upward, f'{package.name} imports sideways or upward: {upward}'
    undeclared = {name: files for name, files in uses.items()
                  if name not in declared(package)}
    assert not undeclared, f'{package.name} imports packages its package.xml omits: {undeclared}'


def test_the_check_sees_a_sideways_import(tmp_path):
    fake = tmp_path / 'esni_explorer'
    fake.mkdir()
    (fake / 'evaluation.py').write_text('from esni_sim.world import World\n')
    (fake / 'memory.py').write_text('import esni_core.grid\nfrom . import memory_file\n')
    uses = imported(fake, tmp_path)
    assert uses == {'esni_sim': {'esni_explorer/evaluation.py'},
                    'esni_core': {'esni_explorer/memory.py'}}
    assert set(uses) - ALLOWED['esni_explorer'] == {'esni_sim'}
