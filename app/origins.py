"""Who may open a websocket to this server: the Origin policy of the handshake (no viser in it).

A browser always sends the page's Origin when it opens a websocket; a page from another site (or another
port, or a foreign name that resolves here: DNS rebinding) must not drive a local screwlab. The handshake
hook that applies the policy is viser_adapter.install_origin_check.
"""

from __future__ import annotations

import ipaddress
import socket
from urllib.parse import urlsplit

LOOPBACK_NAMES = frozenset({"localhost", "localhost.localdomain", "ip6-localhost"})


def _split_host(host: str) -> tuple[str, int | None]:
    """('name or address', port) of a Host header value such as 'a:80' or '[::1]:8080'."""
    parts = urlsplit(f"//{host}")
    try:
        return (parts.hostname or "").lower(), parts.port
    except ValueError:
        return "", None


def _is_address(name: str) -> bool:
    try:
        ipaddress.ip_address(name)
        return True
    except ValueError:
        return False


def _is_loopback(name: str) -> bool:
    try:
        return ipaddress.ip_address(name).is_loopback
    except ValueError:
        return name in LOOPBACK_NAMES


def origin_allowed(origin: str | None, host: str | None, port: int, names=frozenset()) -> bool:
    """May a browser whose page has `origin` use this server (listening on `port`, reached as `host`)?

    No Origin: not a browser (a browser always sends one on a websocket), allowed. Otherwise the page must be
    this server's own (http or https, the Host the browser connected to, the server's port; any loopback name
    or address stands for any other), and that host must be an IP address, a loopback name or one of `names`
    (this machine's names): a foreign name that resolves here (DNS rebinding) is refused, and so are other
    sites, other ports and opaque origins ("null")."""
    if origin is None:
        return True
    try:
        o = urlsplit(origin)
        o_port = o.port or {"http": 80, "https": 443}.get(o.scheme)
    except ValueError:
        return False
    if o.scheme not in ("http", "https") or not o.hostname or o.username or o.password or o.path not in ("", "/"):
        return False
    o_host = o.hostname.lower()
    h_host, h_port = _split_host(host or "")
    h_port = h_port or o_port
    same_host = o_host == h_host or (_is_loopback(o_host) and _is_loopback(h_host))
    if not same_host or o_port != h_port or o_port != port:
        return False
    return _is_address(o_host) or o_host in LOOPBACK_NAMES or o_host in {n.lower() for n in names}


def machine_names() -> frozenset[str]:
    """This machine's host name, short and with ".local" (mDNS), for origin_allowed; no DNS lookup."""
    name = socket.gethostname().lower()
    short = name.split(".")[0]
    return frozenset(n for n in (name, short, f"{short}.local") if n)
