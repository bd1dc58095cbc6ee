"""`esni demo` on the paper home: every stage and all five paper commands succeed."""

import subprocess
import sys


def test_demo_succeeds_and_draws_its_pictures(tmp_path):
    out = tmp_path / 'demo'
    completed = subprocess.run([sys.executable, '-m', 'esni_bringup.cli', 'demo', '--out',
                                str(out)], capture_output=True, text=True, timeout=900)
    report = completed.stdout + completed.stderr
    assert completed.returncode == 0, report
    assert 'tasks: 5/5 succeeded' in report
    for query in ('Bring[banana, bedroom]', 'Navigate[bedroom]', 'Find[computer]',
                  'Swap[cloth, toothbrush]', 'Bring[fruit, balcony]'):
        assert f'query: {query}' in report
    pictures = sorted(path.name for path in out.glob('*.png'))
    assert pictures == ['map.png'] + [f'task_{i}.png' for i in range(1, 6)]
    assert all((out / name).stat().st_size > 10_000 for name in pictures)
    assert sorted(path.name for path in (out / 'logs').glob('*.log')) == [
        'commander.log', 'explorer.log', 'navigator.log', 'segmentation.log', 'sim.log',
        'speech.log', 'web.log']
    # The explorer kept its memory where the demo keeps its state.
    assert (out / 'explorer_memory.npz').stat().st_size > 1_000
