#!/usr/bin/env python3
"""Writes the seed corpora of tests/fuzz/corpus from a real run and the repository's own files.

  python3 tests/fuzz/make_seeds.py RUN_DIR [MCAP_DUMP]

RUN_DIR is the --out folder of a `hil-rig run` (its can.log); MCAP_DUMP is the output of
`fuzz_mcap_seed --dump RUN_DIR/recording.mcap` (one "topic<TAB>json" line per sample), from
which the dds_validate seeds are built. The seeds are the raw material: minimise them with
`tests/fuzz/run.sh` (libFuzzer -merge=1) before committing. The byte layouts written here are
the ones the targets read (see each tests/fuzz/*_fuzz.cpp).
"""
import json
import pathlib
import re
import struct
import sys

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
CORPUS = HERE / "corpus"


def frames_of(log_lines):
    """(stamp_ns, linux_can_id, data bytes, rtr) of candump -l lines."""
    out = []
    for line in log_lines:
        m = re.match(r"\((\d+)\.(\d+)\) \S+ ([0-9A-Fa-f]+)#(R?)([0-9A-Fa-f]*)", line)
        if not m:
            continue
        sec, frac, ident, rtr, data = m.groups()
        stamp = int(sec) * 10**9 + int(frac.ljust(9, "0"))
        can_id = int(ident, 16)
        if len(ident) == 8 and not can_id & 0x20000000:
            can_id |= 0x80000000
        out.append((stamp, can_id, b"" if rtr else bytes.fromhex(data), bool(rtr)))
    return out


def codec_id(linux_id, rtr):
    """CanFrame.id of a Linux can_id (codec.hpp: kEffFlag, kRtrFlag; error frames: class bits)."""
    if linux_id & 0x20000000:
        return linux_id & 0x1FFFFFFF, True
    cid = (0x80000000 | (linux_id & 0x1FFFFFFF)) if linux_id & 0x80000000 else linux_id & 0x7FF
    if rtr:
        cid |= 0x40000000
    return cid, False


def write(target, name, data):
    d = CORPUS / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data if isinstance(data, bytes) else data.encode())


def can_seeds(run_dir):
    lines = (run_dir / "can.log").read_text().splitlines(keepends=True)
    # Stretches of the run: the start (boot-up, NMT), the cruise, the end.
    stretches = {"start": lines[:120], "cruise": lines[len(lines) // 2:len(lines) // 2 + 120], "end": lines[-120:]}
    extra = ["(1700000000.123456) vcan0 12345678#0102\n", "(1700000000.123456) vcan0 123#R\n",
             "(1700000000.123456) vcan0 20000040#0000000000000000\n", "(1700000000.123456) can0 7FF#R8\n"]
    for name, chunk in stretches.items():
        write("candump", name + ".log", "".join(chunk))
        frames = frames_of(chunk)
        codec, canopen, datagram = b"", b"", []
        last_stamp = frames[0][0] if frames else 0
        for stamp, linux_id, data, rtr in frames:
            cid, err = codec_id(linux_id, rtr)
            payload = data.ljust(8, b"\0")[:8]
            codec += struct.pack("<IBB", cid, len(data), int(err)) + payload
            if stamp != last_stamp:
                canopen += b"\x01" + struct.pack("<I", min(stamp - last_stamp, 0xFFFFFFFF))
                last_stamp = stamp
            canopen += b"\x00" + struct.pack("<HB", cid & 0x7FF, len(data)) + payload
            datagram.append(struct.pack(">IB", linux_id, len(data)) + (b"" if rtr else data))
        write("can_codec", name + ".bin", codec)
        write("canopen", name + ".bin", canopen)
        for i in range(0, len(datagram), 17):  # one SYNC cycle's frames a datagram
            batch = datagram[i:i + 17]
            write("cannelloni", f"{name}_{i // 17}.bin",
                  struct.pack(">BBBH", 2, 0, i // 17 & 0xFF, len(batch)) + b"".join(batch))
    write("candump", "forms.log", "".join(extra))
    codec_extra = b""
    for line in extra:
        for stamp, linux_id, data, rtr in frames_of([line]):
            cid, err = codec_id(linux_id, rtr)
            codec_extra += struct.pack("<IBB", cid, len(data), int(err)) + data.ljust(8, b"\0")[:8]
    write("can_codec", "forms.bin", codec_extra)
    # The controller's other inputs to the state machines: valve commands, measurements, faults.
    write("canopen", "commands.bin",
          b"\x02" + b"".join(b"\x02" + struct.pack("<d", v) for v in (1.5, -2.0, 0.0, 9.99, -10.0, 3.0, 0.5, 7.0)) +
          b"\xff" + b"\x01" + struct.pack("<I", 5_000_000) + b"\x04\x02\x02" + struct.pack("<d", 3.1) + b"\x02" +
          struct.pack("<d", 1.2e7) + b"\x05\x01" + struct.pack("<HBI", 0x1000, 1, 2) + b"\x06\x03" + b"\x03\x02\x00")


def yaml_seeds():
    write("params", "params.yaml", (ROOT / "config/params.yaml").read_text())
    for p in sorted((ROOT / "rig/scenarios").glob("*.yaml")) + [ROOT / "rig/dry_run.yaml",
                                                              ROOT / "tests/system/scenarios/short_dive.yaml"]:
        if p.exists():
            write("scenario", p.name, p.read_text())
    write("rig_config", "rig.yaml", (ROOT / "rig/rig.yaml").read_text())


def panel_seeds():
    # As rig/web/www/app.js sends them (JSON.stringify of its objects).
    msgs = {
        "auth": {"type": "auth", "token": "0123456789abcdef0123456789abcdef"},
        "start": {"type": "command", "request_id": "r1", "kind": "start", "target_depth_m": 60, "speed_m_per_min": 2},
        "hold": {"type": "command", "request_id": "r2", "kind": "hold"},
        "resume": {"type": "command", "request_id": "r3", "kind": "resume"},
        "abort": {"type": "command", "request_id": "r4", "kind": "abort"},
        "estop": {"type": "command", "request_id": "r5", "kind": "emergency_stop"},
        "ack": {"type": "ack_alarm", "id": 3},
    }
    for name, m in msgs.items():
        write("panel_protocol", name + ".json", json.dumps(m, separators=(",", ":")))


# --- dds_validate: samples of the recording, in the target's field-by-field layout -----------

def idl_structs():
    """{struct: [(type, name, count)]} of idl/hil.idl, in declaration order."""
    text = re.sub(r"//.*", "", (ROOT / "idl/hil.idl").read_text())
    structs = {}
    for name, body in re.findall(r"struct\s+(\w+)\s*\{(.*?)\};", text, re.S):
        fields = []
        for decl in body.split(";"):
            decl = decl.replace("@key", "").strip()
            if not decl:
                continue
            m = re.match(r"(.+?)\s+(\w+)(?:\[(\d+)\])?$", decl)
            fields.append((m.group(1).strip(), m.group(2), int(m.group(3) or 1)))
        structs[name] = fields
    return structs


TOPIC_TYPES = ["SensorReadings", "GroundTruth", "WinchSpeedInstructions", "WinchStates", "MissionCommand",
               "MissionAck", "MissionStatus", "Alarm", "NodeHealth", "CanBusLoad", "LockstepTick", "LockstepDone",
               "Verdict"]
TOPIC_OF = {"hil/sensor_readings": "SensorReadings", "hil/ground_truth": "GroundTruth",
            "hil/winch_speed_instructions": "WinchSpeedInstructions", "hil/winch_states": "WinchStates",
            "hil/mission_command": "MissionCommand", "hil/mission_ack": "MissionAck",
            "hil/mission_status": "MissionStatus", "hil/alarm": "Alarm", "hil/node_health": "NodeHealth",
            "hil/can_bus_load": "CanBusLoad", "hil/verdict": "Verdict"}


def encode(structs, enums, typ, value):
    """Bytes of one field as fuzz_input.hpp's Input reads it."""
    if typ in structs:
        return b"".join(encode_fields(structs, enums, typ, value))
    if typ == "double":
        return b"\x02" + struct.pack("<d", float(value if value is not None else float("nan")))
    if typ == "boolean":
        return bytes([1 if value else 0])
    if typ.startswith("string"):
        raw = str(value).encode()[:int(re.search(r"<(\d+)>", typ).group(1))]
        return bytes([len(raw)]) + raw
    if typ in enums:
        return struct.pack("<i", enums[typ].index(value) if isinstance(value, str) else int(value))
    size = {"unsigned long long": "<Q", "long long": "<q", "unsigned long": "<I", "long": "<i"}[typ]
    return struct.pack(size, int(value))


def encode_fields(structs, enums, typ, sample):
    for ftype, fname, count in structs[typ]:
        v = sample.get(fname) if isinstance(sample, dict) else None
        if count == 1:
            yield encode(structs, enums, ftype, v if v is not None else 0)
        else:
            vals = list(v or []) + [0] * count
            for x in vals[:count]:
                yield encode(structs, enums, ftype, x)


def dds_seeds(dump):
    structs = idl_structs()
    text = re.sub(r"//.*", "", (ROOT / "idl/hil.idl").read_text())
    enums = {n: [e.strip() for e in body.split(",") if e.strip()] for n, body in re.findall(r"enum\s+(\w+)\s*\{(.*?)\}", text, re.S)}
    seen = {}
    for line in pathlib.Path(dump).read_text().splitlines():
        topic, _, js = line.partition("\t")
        typ = TOPIC_OF.get(topic)
        if not typ or seen.get(typ, 0) >= 2:
            continue
        sample = json.loads(js)
        data = bytes([TOPIC_TYPES.index(typ)]) + b"".join(encode_fields(structs, enums, typ, sample))
        write("dds_validate", f"{typ}_{seen.get(typ, 0)}.bin", data)
        seen[typ] = seen.get(typ, 0) + 1
    # The lockstep types are not recorded: one of each, as the simulator and a node send them.
    write("dds_validate", "LockstepTick.bin", bytes([10]) + struct.pack("<QqqqQ?", 7, 35_000_000, 1, 7, 5_000_000, True))
    write("dds_validate", "LockstepDone.bin", bytes([11]) + struct.pack("<Qqq", 7, 35_000_000, 1) + b"\x0ahil-master" +
          struct.pack("<qqQ", 7, 8, 120))


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    can_seeds(pathlib.Path(sys.argv[1]))
    yaml_seeds()
    panel_seeds()
    if len(sys.argv) > 2:
        dds_seeds(sys.argv[2])


if __name__ == "__main__":
    main()
