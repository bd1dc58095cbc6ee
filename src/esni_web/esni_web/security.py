"""
Who may use the page, and how much: the token, the Origin and Host checks, the rate bounds.

Pure Python, no rclpy, no web framework, so that each rule is tested on its own.

- **Token.** On a loopback address the page needs none (only this machine reaches it, as
  with ``ros2`` itself). On any other address a token is required, made at start and
  printed in the URL as Jupyter does; the page sends it back as ``?token=`` once and then
  as a cookie.
- **Host.** A loopback server answers only requests whose Host header names a loopback
  address (or the bind address): a web page on another site cannot reach it through DNS
  rebinding.
- **Origin.** A WebSocket opened by a browser carries its page's origin. Only the origin
  of the server itself, or one listed in ``allowed_origins``, may connect: another site
  open in the same browser cannot drive the robot. Clients that are not browsers send no
  Origin; the token still applies to them.
- **Rates.** Commands and audio are bounded per connection by token buckets.
"""

import hmac
import ipaddress
import secrets
import time
from typing import Callable, Iterable, Optional
from urllib.parse import urlsplit

LOOPBACK_NAMES = ('localhost', 'ip6-localhost')


def is_loopback(host: str) -> bool:
    """Return whether a host name or address is this machine only."""
    host = host.strip('[]')
    if host.lower() in LOOPBACK_NAMES:
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def make_token() -> str:
    """Return a new random token (32 url-safe characters)."""
    return secrets.token_urlsafe(24)


def token_matches(given: Optional[str], expected: str) -> bool:
    """Return whether ``given`` is the token, in constant time (no timing side channel)."""
    return given is not None and hmac.compare_digest(given.encode(), expected.encode())


def split_host(host_header: str) -> tuple[str, Optional[int]]:
    """Return the name and port of a Host header value (``[::1]:8080`` -> ``::1``, 8080)."""
    parts = urlsplit('//' + host_header)
    try:
        port = parts.port
    except ValueError:
        port = None
    return (parts.hostname or ''), port


class AccessPolicy:
    """The rules of one server: its bind address, port, token and extra allowed origins."""

    def __init__(self, host: str, port: int, token: str = '',
                 allowed_origins: Iterable[str] = ()):
        """
        Make the policy of a server bound to ``host:port``.

        :param token: the token to require; '' on a loopback address means none.
        :raises ValueError: if ``host`` is not loopback and ``token`` is empty.
        """
        if not is_loopback(host) and not token:
            raise ValueError(f'the page would be open to the network on {host} without a '
                             'token: give a token, or bind 127.0.0.1')
        self.host = host
        self.port = int(port)
        self.token = token
        self.allowed_origins = {origin.rstrip('/').lower() for origin in allowed_origins}

    @property
    def needs_token(self) -> bool:
        """Return whether requests must carry the token."""
        return bool(self.token)

    def host_allowed(self, host_header: str) -> bool:
        """Return whether a request's Host header names this server (DNS rebinding check)."""
        name, _ = split_host(host_header)
        if not name:
            return False
        if self.needs_token:
            return True  # the token protects the server; any name that reaches it is fine
        return is_loopback(name) or name == self.host

    def origin_allowed(self, origin: Optional[str], host_header: str) -> bool:
        """
        Return whether a WebSocket from a page of ``origin`` may connect.

        A missing Origin is a client that is not a browser: allowed (the token still
        applies). Otherwise the origin must be this server as the Host header names it, or
        one of ``allowed_origins``.
        """
        if origin is None:
            return True
        origin = origin.rstrip('/').lower()
        if origin in self.allowed_origins:
            return True
        parts = urlsplit(origin)
        if parts.scheme not in ('http', 'https'):
            return False
        return parts.netloc == host_header.lower()

    def authorised(self, given_token: Optional[str]) -> bool:
        """Return whether a request that carries ``given_token`` (or None) may go on."""
        return not self.needs_token or token_matches(given_token, self.token)


class RateLimit:
    """A token bucket: ``rate`` events a second on average, bursts of ``burst``."""

    def __init__(self, rate: float, burst: float,
                 clock: Callable[[], float] = time.monotonic):
        if rate <= 0 or burst <= 0:
            raise ValueError(f'rate and burst must be positive, got {rate} and {burst}')
        self.rate = float(rate)
        self.burst = float(burst)
        self._clock = clock
        self._level = float(burst)
        self._last = clock()

    def allow(self, cost: float = 1.0) -> bool:
        """Take ``cost`` from the bucket; return False (taking nothing) if it holds less."""
        now = self._clock()
        self._level = min(self.burst, self._level + (now - self._last) * self.rate)
        self._last = now
        if self._level < cost:
            return False
        self._level -= cost
        return True

    def wait_time(self, cost: float = 1.0) -> float:
        """Return how long until ``cost`` would be allowed [s]."""
        return max(0.0, (cost - self._level) / self.rate)
