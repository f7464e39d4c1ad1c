#!/usr/bin/env python3
"""can_inject: traffic from outside the rig onto its CAN-over-UDP link (cannelloni format,
docs/icd.md part 2), for the robustness tests (tests/system/robustness.cmake).

  can_inject.py PORT[,PORT...] MODE [--count N] [--seed S]

MODE:
  unknown-ids  N well-formed data frames with ids no node of the rig uses, 60 per datagram
  flood        N datagrams of one such frame each, as fast as the socket sends them
  random       N datagrams of random bytes (1..200 of them), some well formed by chance
  nmt-stop     one NMT "stop all nodes" frame (id 0x000, data 02 00)
  rpdo-zero    N RPDO1 frames to drive 1 (T1), 0 V and control word 0 (disabled), 5 ms apart: on
               an open link they brake T1 again and again and heel the platform past 3 degrees

It sends to 127.0.0.1 from a socket of its own (any port), as any process on the host can.
"""
import argparse
import random
import socket
import struct
import sys
import time

VERSION, OP_DATA = 2, 0


def datagram(frames, seq):
    out = bytearray([VERSION, OP_DATA, seq & 0xFF]) + struct.pack(">H", len(frames))
    for can_id, data in frames:
        out += struct.pack(">IB", can_id, len(data)) + bytes(data)
    return bytes(out)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("ports")
    p.add_argument("mode", choices=["unknown-ids", "flood", "random", "nmt-stop", "rpdo-zero"])
    p.add_argument("--count", type=int, default=1400)
    p.add_argument("--seed", type=int, default=1)
    a = p.parse_args()
    ports = [int(x) for x in a.ports.split(",")]
    rng = random.Random(a.seed)
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sent = 0
    # Ids the drive network does not use (docs/icd.md): 0x300..0x37F.
    unknown = lambda i: 0x300 + (i % 0x80)
    for port in ports:
        addr = ("127.0.0.1", port)
        if a.mode == "unknown-ids":
            for start in range(0, a.count, 60):
                frames = [(unknown(i), [i & 0xFF] * 8) for i in range(start, min(a.count, start + 60))]
                s.sendto(datagram(frames, start // 60), addr)
                sent += 1
        elif a.mode == "flood":
            for i in range(a.count):
                try:
                    s.sendto(datagram([(unknown(i), [0] * 8)], i), addr)
                    sent += 1
                except BlockingIOError:
                    pass
        elif a.mode == "random":
            for _ in range(a.count):
                s.sendto(bytes(rng.getrandbits(8) for _ in range(rng.randint(1, 200))), addr)
                sent += 1
        elif a.mode == "rpdo-zero":
            for i in range(a.count):
                s.sendto(datagram([(0x201, [0] * 6)], i), addr)
                sent += 1
                time.sleep(0.005)
        else:
            s.sendto(datagram([(0x000, [0x02, 0x00])], 0), addr)
            sent += 1
    print(f"can_inject: {a.mode}: {sent} datagrams to port(s) {a.ports}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
