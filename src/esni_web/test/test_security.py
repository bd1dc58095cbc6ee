"""The page's safety rules on their own: loopback, the token, Host, Origin, the rate bounds."""

import math

from esni_web.security import (AccessPolicy, is_loopback, make_token, RateLimit, split_host,
                               token_matches)
from hypothesis import given, settings, strategies as st
import pytest

PORT = 8080


class Clock:
    """A clock the test moves by hand [s]."""

    def __init__(self, now: float = 100.0):
        self.now = now

    def __call__(self) -> float:
        return self.now


@pytest.mark.parametrize('host', ['127.0.0.1', '127.3.4.5', '::1', '[::1]', 'localhost',
                                  'LocalHost', 'ip6-localhost'])
def test_loopback_hosts(host):
    assert is_loopback(host)


@pytest.mark.parametrize('host', ['0.0.0.0', '::', '192.168.1.20', '10.0.0.1', 'evil.example',
                                  'localhost.evil.example', '127.0.0.1.evil.example', '',
                                  'robot.local'])
def test_hosts_that_are_not_loopback(host):
    assert not is_loopback(host)


def test_split_host():
    assert split_host('127.0.0.1:8080') == ('127.0.0.1', 8080)
    assert split_host('[::1]:8080') == ('::1', 8080)
    assert split_host('Example.org') == ('example.org', None)
    assert split_host('robot:notaport') == ('robot', None)
    assert split_host('') == ('', None)


def test_token_matches():
    token = make_token()
    assert token_matches(token, token)
    assert not token_matches(None, token)
    assert not token_matches('', token)
    assert not token_matches(token[:-1], token)
    assert not token_matches(token + 'x', token)
    assert not token_matches(token.upper() if token != token.upper() else token.lower(),
                             token)
    assert not token_matches('é' * 5, token)  # not ASCII: refused, not an exception


def test_tokens_are_new_each_time_and_url_safe():
    tokens = {make_token() for _ in range(50)}
    assert len(tokens) == 50
    for token in tokens:
        assert len(token) == 32
        assert all(c.isalnum() or c in '-_' for c in token)


@pytest.mark.parametrize('host', ['0.0.0.0', '::', '192.168.1.20'])
def test_a_network_address_without_a_token_is_refused(host):
    with pytest.raises(ValueError, match=f'open to the network on {host} without a token'):
        AccessPolicy(host, PORT)
    assert AccessPolicy(host, PORT, token='secret').needs_token


def test_loopback_needs_no_token_unless_given_one():
    open_policy = AccessPolicy('127.0.0.1', PORT)
    assert not open_policy.needs_token
    assert open_policy.authorised(None) and open_policy.authorised('anything')
    guarded = AccessPolicy('127.0.0.1', PORT, token='secret')
    assert guarded.needs_token
    assert guarded.authorised('secret')
    assert not guarded.authorised(None)
    assert not guarded.authorised('')
    assert not guarded.authorised('Secret')


@pytest.mark.parametrize('header', ['127.0.0.1:8080', '127.0.0.1', 'localhost:8080',
                                    '[::1]:8080', 'LOCALHOST:8080'])
def test_loopback_policy_answers_loopback_host_names(header):
    assert AccessPolicy('127.0.0.1', PORT).host_allowed(header)


@pytest.mark.parametrize('header', ['evil.example', 'evil.example:8080', '192.168.1.20:8080',
                                    'localhost.evil.example:8080',
                                    '127.0.0.1.evil.example:8080', ''])
def test_loopback_policy_refuses_other_host_names(header):
    """DNS rebinding: evil.example resolving to 127.0.0.1 must not reach the robot."""
    assert not AccessPolicy('127.0.0.1', PORT).host_allowed(header)


def test_a_token_policy_answers_any_host_name():
    policy = AccessPolicy('0.0.0.0', PORT, token='secret')
    assert policy.host_allowed('robot.local:8080')
    assert policy.host_allowed('192.168.1.20:8080')
    assert not policy.host_allowed('')


def test_origin_of_the_server_itself_is_allowed():
    policy = AccessPolicy('127.0.0.1', PORT)
    assert policy.origin_allowed('http://127.0.0.1:8080', '127.0.0.1:8080')
    assert policy.origin_allowed('http://127.0.0.1:8080/', '127.0.0.1:8080')
    assert policy.origin_allowed('https://LOCALHOST:8080', 'localhost:8080')


@pytest.mark.parametrize('origin', ['http://evil.example', 'http://evil.example:8080',
                                    'http://127.0.0.1:8081', 'http://localhost:8080', 'null',
                                    'file://', 'ws://127.0.0.1:8080', ''])
def test_other_origins_are_refused(origin):
    policy = AccessPolicy('127.0.0.1', PORT)
    assert not policy.origin_allowed(origin, '127.0.0.1:8080')


def test_allowed_origins_may_connect():
    policy = AccessPolicy('0.0.0.0', PORT, token='secret',
                          allowed_origins=['https://Care.example.org/'])
    assert policy.origin_allowed('https://care.example.org', 'robot.local:8080')
    assert policy.origin_allowed('https://care.example.org/', 'robot.local:8080')
    assert not policy.origin_allowed('https://other.example.org', 'robot.local:8080')
    assert not policy.origin_allowed('http://care.example.org', 'robot.local:8080')


def test_a_missing_origin_is_a_client_that_is_not_a_browser():
    assert AccessPolicy('127.0.0.1', PORT).origin_allowed(None, '127.0.0.1:8080')


def test_rate_limit_bursts_then_refills_at_its_rate():
    clock = Clock()
    limit = RateLimit(rate=0.5, burst=3, clock=clock)
    assert [limit.allow() for _ in range(4)] == [True, True, True, False]
    assert limit.wait_time() == pytest.approx(2.0)
    clock.now += 1.0
    assert not limit.allow()
    assert limit.wait_time() == pytest.approx(1.0)
    clock.now += 1.0
    assert limit.allow()
    assert not limit.allow()
    clock.now += 1000.0  # a long pause refills at most the burst
    assert [limit.allow() for _ in range(4)] == [True, True, True, False]


def test_rate_limit_refusal_takes_nothing():
    clock = Clock()
    limit = RateLimit(rate=10.0, burst=100, clock=clock)
    assert limit.allow(70)
    assert not limit.allow(40)  # 30 left: refused, and the 30 stay
    assert limit.allow(30)
    assert not limit.allow(1)
    assert limit.wait_time(50) == pytest.approx(5.0)
    assert not limit.allow(101)  # more than a burst is never allowed
    clock.now += 1e6
    assert not limit.allow(101)
    assert limit.wait_time(0) == 0.0


@pytest.mark.parametrize('rate, burst', [(0, 1), (-1, 1), (1, 0), (1, -2)])
def test_rate_limit_bounds_must_be_positive(rate, burst):
    with pytest.raises(ValueError, match='must be positive'):
        RateLimit(rate, burst)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(rate=st.floats(0.1, 10.0), burst=st.integers(1, 10),
       steps=st.lists(st.floats(0.0, 3.0), min_size=1, max_size=40))
def test_rate_limit_never_allows_more_than_burst_plus_rate_times_time(rate, burst, steps):
    clock = Clock(0.0)
    limit = RateLimit(rate, burst, clock=clock)
    allowed = 0
    for step in steps:
        clock.now += step
        while limit.allow():
            allowed += 1
        assert limit.wait_time() > 0.0
    assert allowed <= burst + rate * clock.now + 1e-6
    # and no fewer than earned: a full burst first, then what each pause refilled (a full
    # bucket earns nothing more), whole events only
    earned = burst + sum(math.floor(min(burst, step * rate) - 1e-9) for step in steps[1:])
    assert allowed >= earned
