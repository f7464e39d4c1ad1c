#!/usr/bin/env python3
"""A CAN listener on the rig's udp:// transport (cannelloni datagrams): binds 127.0.0.1:PORT,
prints "listening", and writes every frame it gets, one "ID#DATA" line each (candump's notation:
3 hex digits for an 11-bit id, 8 for a 29-bit one, ID#R for a remote frame), to OUT once it has
WANT frames or 60 s have passed.

Usage: can_listener.py PORT OUT WANT
"""
import socket, struct, sys, time
port, path, want = int(sys.argv[1]), sys.argv[2], int(sys.argv[3])
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
s.bind(("127.0.0.1", port))
s.settimeout(0.5)
print("listening", flush=True)
frames, deadline = [], time.monotonic() + 60
while len(frames) < want and time.monotonic() < deadline:
    try:
        d, _ = s.recvfrom(2048)
    except socket.timeout:
        continue
    at = 5  # cannelloni: version, op code, sequence, count (u16 BE), then the frames
    for _ in range(struct.unpack_from(">H", d, 3)[0]):
        cid, n = struct.unpack_from(">IB", d, at)
        at += 5
        ident = "%08X" % (cid & 0x1FFFFFFF) if cid & 0x80000000 else "%03X" % (cid & 0x7FF)
        if cid & 0x40000000:
            frames.append(ident + "#R")
        else:
            frames.append(ident + "#" + d[at:at + n].hex().upper())
            at += n
open(path, "w").write("".join(f + "\n" for f in frames))
