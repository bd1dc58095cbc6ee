"""
Draw the README's pictures of the navigator (needs esni_bringup's renderer and matplotlib).

Usage: source env.sh && python3 tools/navigator_figures.py
Writes ``paper_example.png`` (the paper's trajectory: bedroom -> apple in the kitchen ->
studio -> balcony, with the boundary-point waypoints) and ``first_vs_shortest.png`` (the
same start and goal planned with first-found and with shortest-route boundary points)
in ``src/esni_navigator/doc/``. It lives here, not in the navigator, because it draws
with ``esni_bringup`` (a package above the navigator).
"""

import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
HERE = ROOT / 'src' / 'esni_navigator' / 'doc'
sys.path[:0] = [str(p) for p in sorted((ROOT / 'src').iterdir()) if (p / 'setup.py').exists()]


def main() -> int:
    """Draw both pictures; print where they are."""
    from esni_core.render import render_scene
    from esni_core.home_io import load_home
    from esni_core.knowledge import load_knowledge_base
    from esni_eval.navigation_evaluation import known_home
    from esni_navigator.planners import plan_on
    from esni_navigator.targets import resolve
    kb = load_knowledge_base()
    home = load_home('paper', kb)
    known = known_home(home, kb)
    objects = [(o.name, o.cell, o.movable) for o in known.objects]
    robot = (5, 20)
    apple = resolve('object', known.walkable, known.layout, known.objects, robot, name='apple')
    to_apple = plan_on('esni', known.walkable, known.layout, robot, apple.cell)
    balcony = resolve('section', known.walkable, known.layout, known.objects, apple.cell,
                      name='balcony', section_goal='nearest')
    to_balcony = plan_on('esni', known.walkable, known.layout, apple.cell, balcony.cell)
    route = to_apple.section_path + to_balcony.section_path[1:]
    result = render_scene(str(HERE / 'paper_example.png'), known.occupancy, known.labels,
                          known.names, to_apple.waypoints + to_balcony.waypoints, objects,
                          robot, plan=to_balcony.path, trajectory=to_apple.path,
                          title=f'esni: {" -> ".join(route)} ({to_apple.length} + '
                                f'{to_balcony.length} moves)')
    print(result.path)
    start, goal = (14, 26), (37, 24)
    first = plan_on('esni', known.walkable, known.layout, start, goal, choice='first')
    best = plan_on('esni', known.walkable, known.layout, start, goal)
    result = render_scene(str(HERE / 'first_vs_shortest.png'), known.occupancy, known.labels,
                          known.names, first.waypoints + best.waypoints, objects, start,
                          plan=best.path, trajectory=first.path,
                          title=f'first-found boundary points (solid, {first.length} moves) vs '
                                f'shortest route (dashed, {best.length})')
    print(result.path)
    return 0


if __name__ == '__main__':
    sys.exit(main())
