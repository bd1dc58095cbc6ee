"""The page's URL: how web_node prints it, and how `esni up` and `esni demo` find it in its log."""

import re
from typing import Optional

# web_node logs 'page: <url>' once it listens; the supervisor's callers pick it out.
_LOGGED = re.compile(r'\bpage: (https?://\S+)')


def page_url(host: str, port: int, token: str = '') -> str:
    """Return the URL to open, with the token as Jupyter prints it."""
    shown = '127.0.0.1' if host in ('0.0.0.0', '::') else host
    shown = f'[{shown}]' if ':' in shown else shown
    return f'http://{shown}:{port}/' + (f'?token={token}' if token else '')


def logged_line(url: str) -> str:
    """Return the log line that announces the page."""
    return f'page: {url}'


def find_page_url(line: str) -> Optional[str]:
    """Return the URL a web_node log line announces, or None."""
    match = _LOGGED.search(line)
    return match.group(1) if match else None
