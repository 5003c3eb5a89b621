"""Scheduler addresses (:func:`cmsgen.runtime.dask_client.check_address`): what Dask can
connect by passes, anything else is one :class:`InputError` naming the option or the
environment variable — at once, before a Dask client exists (Dask itself retried for some
20 s, then failed with a ``ValueError`` and a traceback of ``Client.__del__``)."""

from __future__ import annotations

import time

import pytest

from cmsgen.errors import InputError
from cmsgen.runtime import cluster
from cmsgen.runtime.cluster import Runner, open_runner
from cmsgen.runtime.dask_client import check_address


@pytest.mark.parametrize(("address", "want"), [
    ("tcp://10.0.0.2:8786", "tcp://10.0.0.2:8786"),
    ("  tcp://host.example:8786 ", "tcp://host.example:8786"),
    ("127.0.0.1:8786", "127.0.0.1:8786"),
    ("tcp://[::1]:8786", "tcp://[::1]:8786"),
    ("tls://10.0.0.2:8786", "tls://10.0.0.2:8786"),
    ("ws://h:1", "ws://h:1"),
    ("wss://h:65535", "wss://h:65535"),
], ids=["tcp", "spaces", "no-scheme", "ipv6", "tls", "ws", "wss-top-port"])
def test_scheduler_addresses_accepted(address, want):
    assert check_address(address) == want


@pytest.mark.parametrize(("address", "fragment"), [
    ("bogus", "no port"),
    ("tcp://nohost", "no port"),
    ("udp://127.0.0.1:1", "unknown scheme 'udp'"),
    ("http://127.0.0.1:8787", "unknown scheme 'http'"),
    ("tcp://:8786", "bad host ''"),
    ("tcp://h:0", "1 … 65535"),
    ("tcp://h:99999", "1 … 65535"),
    ("tcp://h:port", "1 … 65535"),
    ("tcp://h:8786/status", "1 … 65535"),
    ("::1:8786", "brackets"),
    ("inproc://10.0.0.2/123/1", "inside one process"),
    ("", "no port"),
], ids=["word", "no-port", "udp", "http", "no-host", "port-zero", "port-too-big",
        "port-word", "path", "ipv6-unbracketed", "inproc", "empty"])
def test_scheduler_addresses_refused(address, fragment):
    with pytest.raises(InputError) as info:
        check_address(address, "--scheduler")
    assert info.value.key == "--scheduler"
    assert fragment in info.value.message and "tcp://HOST:PORT" in info.value.message


@pytest.mark.parametrize(("option", "env", "key"), [
    ("bogus", None, "scheduler"), (None, "bogus", cluster.ENV),
    ("udp://127.0.0.1:1", None, "scheduler"), (None, "udp://127.0.0.1:1", cluster.ENV)],
    ids=["option", "environment", "option-udp", "environment-udp"])
def test_a_malformed_scheduler_is_refused_when_the_runner_opens(monkeypatch, option, env,
                                                                key):
    if env is None:
        monkeypatch.delenv(cluster.ENV, raising=False)
    else:
        monkeypatch.setenv(cluster.ENV, env)
    t0 = time.perf_counter()
    with pytest.raises(InputError, match=r"is not of the form tcp://HOST:PORT") as info:
        with open_runner(None, option):
            pytest.fail("a runner opened on a malformed scheduler address")
    assert info.value.key == key and time.perf_counter() - t0 < 5


def test_a_runner_refuses_a_malformed_scheduler():
    with pytest.raises(InputError, match=r"^sched: 'bogus' is not of the form"):
        Runner(scheduler="bogus", where="sched")


@pytest.mark.parametrize(("env", "argv", "named"), [
    ({cluster.ENV: "bogus"}, [], cluster.ENV),
    ({cluster.ENV: "udp://127.0.0.1:1"}, [], cluster.ENV),
    ({}, ["--scheduler", "bogus"], "--scheduler"),
], ids=["environment-word", "environment-udp", "option-word"])
def test_cli_refuses_a_malformed_scheduler_at_once(monkeypatch, capsys, tmp_path, env, argv,
                                                   named):
    from cmsgen.cli.main import main

    from structures import MODELS

    monkeypatch.delenv(cluster.ENV, raising=False)
    for k, v in env.items():
        monkeypatch.setenv(k, v)
    t0 = time.perf_counter()
    assert main(["eig", str(MODELS / "platform_with_panels.toml"), "--modes", "4", "--quiet",
                 *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"cmsgen: error: {named}: ") and "tcp://HOST:PORT" in err
    assert err.count("\n") == 1 and time.perf_counter() - t0 < 10
