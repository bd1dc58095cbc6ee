"""
Summarise colcon's JUnit results and fail on packages that ran no test.

colcon treats pytest's exit code 5 (no tests collected) as success, so a package whose tests
all vanished would pass silently. This reads every result file under build/, prints a line
per package and the closing line ``tests: N passed, N failed, N skipped``, and exits 1 if
any test failed or errored, or any package with a package.xml ran no test at all.
"""

import pathlib
import sys
import xml.etree.ElementTree as ElementTree


def count_results(xml_file: pathlib.Path) -> dict:
    """Count passed, failed and skipped test cases in one JUnit XML file."""
    counts = {'passed': 0, 'failed': 0, 'skipped': 0}
    root = ElementTree.parse(xml_file).getroot()
    for case in root.iter('testcase'):
        if case.find('failure') is not None or case.find('error') is not None:
            counts['failed'] += 1
        elif case.find('skipped') is not None:
            counts['skipped'] += 1
        else:
            counts['passed'] += 1
    return counts


def main(build_dir: str) -> int:
    """Print the per-package and total counts; return the process exit code."""
    build = pathlib.Path(build_dir)
    src = build.parent / 'src'
    packages = sorted(p.parent.name for p in src.glob('*/package.xml'))
    totals = {'passed': 0, 'failed': 0, 'skipped': 0}
    empty = []
    for package in packages:
        files = sorted((build / package).glob('pytest.xml'))
        files += sorted((build / package / 'test_results').rglob('*.xml'))
        counts = {'passed': 0, 'failed': 0, 'skipped': 0}
        for xml_file in files:
            for key, value in count_results(xml_file).items():
                counts[key] += value
        ran = counts['passed'] + counts['failed']
        if ran == 0:
            empty.append(package)
        print(f'  {package:20s} {counts["passed"]:5d} passed {counts["failed"]:4d} failed '
              f'{counts["skipped"]:4d} skipped')
        for key in totals:
            totals[key] += counts[key]
    for package in empty:
        print(f'error: package {package} ran no test (pytest exit code 5 or no results file)')
    print(f'tests: {totals["passed"]} passed, {totals["failed"]} failed, '
          f'{totals["skipped"]} skipped')
    return 1 if totals['failed'] or empty else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else 'build'))
