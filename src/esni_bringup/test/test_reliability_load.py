"""
The load cases of ``bench/reliability.py`` in their CI sizes; the bench runs the long ones.

- a burst of 200 commands to the whole graph (paper home, explored first): the commander's
  bounded queue (10 waiting) takes what it can, refuses the rest with "my queue is full",
  and every command gets exactly one final status and one reply, ids without gaps;
- 10 000 move calls to a sim_node: all answered, the step count equals the successful
  moves, the sim keeps answering other calls;
- a 120x120 rooms home explored and segmented with the pure pipeline (400x400 in the bench);
- a 45 s soak: random commands on random homes, no stuck goal, no object lost, RSS growth
  of each node within ``RSS_BOUND_MB`` (the bench's ``--soak-minutes 60`` is the long one).
Each prints its row of the table.
"""

from esni_bringup import reliability
import pytest


SOAK_SECONDS = 45.0


def show(row) -> None:
    print(f'\n| {row.case} | {row.expected} | {row.observed} |')


# The sim-only cases run first: the moves need the only sim of this ROS domain.


def test_10000_move_calls_keep_the_sim_correct_and_responsive():
    row = reliability.case_moves(10_000)
    show(row)
    assert row.ok, row.observed


def test_a_rooms_home_explored_and_segmented():
    row = reliability.case_pipeline(120, seed=0)
    show(row)
    assert row.ok, row.observed


@pytest.fixture(scope='module')
def graph(tmp_path_factory):
    with reliability.explored_graph('paper', 'load_user', overrides={
            'sim': {'objects': 'sampled'}, 'commander': {'timeouts.server': 3.0}},
            log_dir=tmp_path_factory.mktemp('logs')) as rig:
        yield rig


def test_a_burst_of_200_commands_each_gets_one_final_status(graph):
    _, user = graph
    row = reliability.case_burst(user, 200)
    show(row)
    assert row.ok, row.observed


def test_a_short_soak_has_no_stuck_goal_no_lost_object_and_bounded_memory(graph, tmp_path):
    graph, user = graph
    report = reliability.soak(graph, user, SOAK_SECONDS, seed=1, home_dir=tmp_path)
    row = reliability.soak_row(report, SOAK_SECONDS)
    show(row)
    assert not report.stuck, report.stuck
    assert not report.lost, report.lost
    assert not report.left_active, report.left_active
    assert report.commands >= 5, row.observed
    growth = report.growth()
    assert max(growth.values()) <= reliability.RSS_BOUND_MB, growth
    assert all(graph.alive(name) for name in reliability.NODE_NAMES), graph.output()
