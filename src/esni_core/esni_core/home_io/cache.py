"""
``load_home_cached``: ``load_home`` memoised by file version.

Apart from the loaders because memoising is a policy of its callers (the simulator resets
the same home for every trial), not part of any format.
"""

from esni_core.home import Home
from esni_core.home_io.dispatch import load_home
from esni_core.home_io.errors import HomeFormatError
from esni_core.home_io.reading import resolve
from esni_core.knowledge import KnowledgeBase

# Loaded homes by (file, modification time, size, knowledge base, objects mode, seed or None):
# parsing a 40x40 home costs ~0.1 s, and an experiment resets the same home for every trial.
# Callers never modify a loaded Home, so one can serve many.
_HOME_CACHE: dict[tuple, Home] = {}
_HOME_CACHE_SIZE = 32


def load_home_cached(source: str, knowledge_base: KnowledgeBase, seed: int,
                     objects: str) -> Home:
    """
    Return ``load_home(source, knowledge_base, seed, objects)``, memoised.

    A file is read again when its modification time or size changes. The seed is part of
    the key only when the objects are sampled. The Home returned is shared: do not modify it.

    :raises ValueError: as ``load_home`` does.
    """
    try:
        path = resolve(source)
        stat = path.stat()
        file_key = (str(path.resolve()), stat.st_mtime_ns, stat.st_size)
    except (HomeFormatError, OSError):
        return load_home(source, knowledge_base, seed=seed, objects=objects)  # it explains
    key = (file_key, knowledge_base, objects)
    home = _HOME_CACHE.get(key + (None,)) or _HOME_CACHE.get(key + (seed,))
    if home is None:
        home = load_home(source, knowledge_base, seed=seed, objects=objects)
        seeded = objects == 'sampled' or home.metadata.get('objects') == 'sampled'
        while len(_HOME_CACHE) >= _HOME_CACHE_SIZE:
            _HOME_CACHE.pop(next(iter(_HOME_CACHE)))
        _HOME_CACHE[key + (seed if seeded else None,)] = home
    return home
