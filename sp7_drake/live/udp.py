"""UDP endpoints for the live commands: HOST:PORT parsing and non-blocking sockets."""

from __future__ import annotations

import ipaddress
import socket

from sp7_drake.cli.errors import ArgumentError

MAX_DATAGRAM = 2048
"""Receive buffer per datagram [bytes]; anything longer is cut and then refused by size."""


def parse_endpoint(text: str, option: str) -> tuple[str, int]:
    """'HOST:PORT' (IPv4 address) -> (host, port); ArgumentError naming option otherwise."""
    host, sep, port_text = text.rpartition(":")
    try:
        if not sep:
            raise ValueError("expected HOST:PORT")
        ipaddress.IPv4Address(host)
        port = int(port_text)
        if not 0 <= port <= 65535:
            raise ValueError("port outside 0-65535")
    except ValueError as e:
        raise ArgumentError(f"{option} {text!r}: {e} (give an IPv4 address and a port, "
                            f"e.g. 127.0.0.1:18004)") from None
    return host, port


def is_loopback(host: str) -> bool:
    return ipaddress.IPv4Address(host).is_loopback


def bound_socket(endpoint: tuple[str, int], option: str) -> socket.socket:
    """A non-blocking UDP socket bound to endpoint; ArgumentError naming option if the
    address cannot be bound (in use, not local)."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 20)
        sock.bind(endpoint)
    except OSError as e:
        sock.close()
        raise ArgumentError(f"{option} {endpoint[0]}:{endpoint[1]}: cannot listen there: "
                            f"{e.strerror or e}") from None
    sock.setblocking(False)
    return sock


def drain(sock: socket.socket, limit: int = 10_000):
    """Yield (data, source) of every datagram waiting on sock (at most limit)."""
    for _ in range(limit):
        try:
            yield sock.recvfrom(MAX_DATAGRAM)
        except (BlockingIOError, InterruptedError):
            return
        except ConnectionError:  # an ICMP error of an earlier send: nothing to read
            continue


def send(sock: socket.socket, data: bytes, destination) -> bool:
    """Send one datagram; False (and nothing raised) if the network refused it."""
    try:
        sock.sendto(data, destination)
        return True
    except (BlockingIOError, ConnectionError, OSError):
        return False
