"""Test fixtures: hand-made grids from ASCII and random labelled grids."""

import networkx as nx
import numpy as np


def ascii_grid(rows: list[str], names: str = ''):
    """
    Return ``(walkable, labels, names)`` of an ASCII grid; the first row is the top.

    ``#`` wall, ``f`` furniture (not walkable, unlabelled), ``.`` free and unlabelled, a
    capital letter a free cell of the section named by that letter in lower case (or by
    ``names``' order when given: 'AB' -> names ['a', 'b']).
    """
    height, width = len(rows), len(rows[0])
    letters = names or ''.join(sorted({c for row in rows for c in row if c.isupper()}))
    walkable = np.zeros((height, width), dtype=bool)
    labels = np.full((height, width), -1, dtype=np.int16)
    for r, row in enumerate(rows):
        y = height - 1 - r
        for x, char in enumerate(row):
            walkable[y, x] = char not in '#f'
            if char.isupper():
                labels[y, x] = letters.index(char)
    return walkable, labels, [c.lower() for c in letters]


def adjacency_graph(labels: np.ndarray, names: list[str], walkable: np.ndarray) -> nx.Graph:
    """
    Return a section graph of ``labels`` with ``boundary`` on each edge.

    A stand-in for hand-made grids in these tests only; the built-in homes use
    ``esni_segmentation.graph.section_graph``.
    """
    graph = nx.Graph()
    graph.add_nodes_from(names)
    height, width = labels.shape
    for y in range(height):
        for x in range(width):
            a = labels[y, x]
            if a < 0 or not walkable[y, x]:
                continue
            for nx_, ny in ((x + 1, y), (x, y + 1), (x - 1, y), (x, y - 1)):
                if not (0 <= nx_ < width and 0 <= ny < height):
                    continue
                b = labels[ny, nx_]
                if b < 0 or b == a or not walkable[ny, nx_]:
                    continue
                na, nb = names[a], names[b]
                if not graph.has_edge(na, nb):
                    graph.add_edge(na, nb, boundary={na: [], nb: []})
                side = graph.edges[na, nb]['boundary'][na]
                if (x, y) not in side:
                    side.append((x, y))
    return graph


def random_labelled_grid(seed: int, width: int, height: int, wall_fraction: float,
                         sections: int):
    """
    Return ``(walkable, labels, names)``: random walls, labels by nearest of random seeds.

    Labels are left off some free cells (10 %) to exercise the spreading of labels.
    """
    rng = np.random.default_rng(seed)
    walkable = rng.random((height, width)) >= wall_fraction
    ys, xs = np.mgrid[0:height, 0:width]
    centres = rng.integers(0, [width, height], size=(sections, 2))
    distance = np.stack([np.abs(xs - cx) + np.abs(ys - cy) for cx, cy in centres])
    labels = np.argmin(distance, axis=0).astype(np.int16)
    labels[~walkable] = -1
    labels[rng.random((height, width)) < 0.1] = -1
    names = [f's{i}' for i in range(sections)]
    return walkable, labels, names
