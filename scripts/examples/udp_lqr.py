#!/usr/bin/env python3
"""The paper's LQR (96), u_k = K_lqr x(s_j), as the controller of `twin serve`: the
template for a controller in any language (the protocol: docs/udp.md). Only socket,
struct and numpy; the gain comes from `twin design SCENE --json`.

    twin serve scenes/nipvss.yaml --listen 127.0.0.1:5555 --out out &
    python3 scripts/examples/udp_lqr.py scenes/nipvss.yaml --connect 127.0.0.1:5555
"""
import argparse, json, socket, struct, subprocess, sys

import numpy as np

HEADER = struct.Struct("<4sHHQ")  # magic, version, type, session
HELLO, WELCOME, MEASUREMENT, TICK, COMMAND, BYE = 1, 2, 3, 4, 5, 6

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("scene")
parser.add_argument("--connect", default="127.0.0.1:5555", help="the serving twin's HOST:PORT")
parser.add_argument("--twin", default="twin", help="the twin executable, for the gain")
args = parser.parse_args()
K = np.array(json.loads(subprocess.check_output([args.twin, "design", args.scene, "--json"]))["K_lqr"])
host, port = args.connect.rsplit(":", 1)
twin = (socket.gethostbyname(host), int(port))

sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
sock.settimeout(10.0)  # the twin silent this long: give up
sock.sendto(HEADER.pack(b"TWIN", 1, HELLO, 0), twin)
session, n, m = None, 0, 0
newest = previous = None  # (j, x(s_j)) as the twin's receiver accepted them
answered = (-1, b"")  # the last tick answered and its command, sent again if asked again
while True:
    data, sender = sock.recvfrom(2048)
    if sender != twin or len(data) < HEADER.size:
        continue
    magic, version, kind, sid = HEADER.unpack_from(data)
    if magic != b"TWIN" or version != 1 or (session is not None and sid != session):
        continue
    body = data[HEADER.size:]
    if kind == WELCOME and session is None:
        n, m, period_ns, N1, N2, pace, _, duration_ns = struct.unpack("<IIqiiIIq", body)
        session = sid
    elif kind == MEASUREMENT and session is not None:
        k, s_ns, sent_ns, flags, count = struct.unpack_from("<qqqII", body)
        x = np.array(struct.unpack_from(f"<{n}d", body, 32))
        previous, newest = newest, (k, x)
    elif kind == TICK and session is not None:
        k, s_ns = struct.unpack("<qq", body)
        if k == answered[0]:
            sock.sendto(answered[1], twin)
            continue
        # the newest measurement taken before s_k; u = 0 before the first, as (2) sets
        usable = previous if newest is not None and newest[0] >= k else newest
        u = K @ usable[1] if usable is not None else np.zeros(m)
        flags = 1 if usable is not None else 0  # the state the gain acted on follows
        x_gain = usable[1] if usable is not None else np.zeros(0)
        command = HEADER.pack(b"TWIN", 1, COMMAND, session) + struct.pack(
            f"<qqII{m}d{len(x_gain)}d", k, 0, flags, m, *u, *x_gain)
        sock.sendto(command, twin)
        answered = (k, command)
    elif kind == BYE and session is not None:
        status, _, last_k = struct.unpack("<IIq", body)
        name = ["ok", "fell", "rail_limit", "diverged", "interrupted", "controller_lost"][min(status, 5)]
        print(f"udp_lqr: the twin's run ended at k = {last_k} ({name})", file=sys.stderr)
        break
