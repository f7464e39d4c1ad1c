#!/usr/bin/env python3
"""Writes hil.dbc (the drive network of the HIL rig) to stdout.

The DBC is checked in; this script is how it was written, so that the 36 messages stay
regular. Run: python3 interfaces/can/gen_dbc.py > interfaces/can/hil.dbc
The scalings and ranges here must match interfaces/can/codec.hpp (the codec test checks it).
"""

DRIVES = ["T1", "T2", "T3", "T4", "M1", "M2", "M3", "M4"]  # CANopen node ids 1..8
MASTER = "SPEED_CTRL"
CLOCK = "RIG_CLOCK"  # the lockstep time master (hil-simulator), which sends TIME in lockstep only
MASTER_NODE_ID = 0x10
ALL_DRIVES = ",".join(DRIVES)

msgs = []   # (id, name, dlc, producer, [signal lines], cycle_ms or None, comment)
vals = []   # VAL_ lines
comments = []


def sig(name, start, length, signed, factor, offset, lo, hi, unit, receivers):
    sign = "-" if signed else "+"
    return (f' SG_ {name} : {start}|{length}@1{sign} ({factor},{offset}) [{lo}|{hi}] '
            f'"{unit}" {receivers}')


msgs.append((0x000, "NMT_Command", 2, MASTER, [
    sig("NMT_CommandSpecifier", 0, 8, False, 1, 0, 0, 255, "", ALL_DRIVES),
    sig("NMT_NodeId", 8, 8, False, 1, 0, 0, 127, "", ALL_DRIVES),
], None, "NMT module control (event): start/stop/pre-operational/reset; node id 0 = all"))
vals.append('VAL_ 0 NMT_CommandSpecifier 1 "Start" 2 "Stop" 128 "EnterPreOperational" '
            '129 "ResetNode" 130 "ResetCommunication" ;')

msgs.append((0x080, "SYNC", 1, MASTER, [
    sig("SYNC_Counter", 0, 8, False, 1, 0, 1, 240, "", ALL_DRIVES),
], 5, "SYNC at the layer-3 period (5 ms); the counter runs 1..240 (DLC 0 also accepted)"))

msgs.append((0x100, "TIME", 6, CLOCK, [
    sig("TIME_Milliseconds", 0, 28, False, 1, 0, 0, 86399999, "ms", MASTER),
    sig("TIME_Days", 32, 16, False, 1, 0, 0, 65535, "d", MASTER),
], None, "TIME of day (CiA 301), lockstep only: the simulated time of the step, sent after the "
         "step's drive frames; the master takes the frames before it as that step's"))

for i, d in enumerate(DRIVES):
    node = i + 1
    msgs.append((0x200 + node, f"RPDO1_{d}", 6, MASTER, [
        sig(f"ValveCmd_{d}", 0, 32, True, "1e-05", 0, -10, 10, "V", d),
        sig(f"ControlWord_{d}", 32, 16, False, 1, 0, 0, 65535, "", d),
    ], 5, f"Valve command to drive {d} (node {node}), synchronous: applied at the next SYNC"))
    msgs.append((0x180 + node, f"TPDO1_{d}", 8, d, [
        sig(f"MotorSpeed_{d}", 0, 16, True, 0.002, 0, -50, 50, "rad/s", MASTER),
        sig(f"LoadPressure_{d}", 16, 32, True, 1, 0, -20000000, 20000000, "Pa", MASTER),
        sig(f"StatusWord_{d}", 48, 16, False, 1, 0, 0, 65535, "", MASTER),
    ], 5, f"Measurements of drive {d} (node {node}), sent on every SYNC"))
    msgs.append((0x080 + node, f"EMCY_{d}", 8, d, [
        sig(f"ErrorCode_{d}", 0, 16, False, 1, 0, 0, 65535, "", MASTER),
        sig(f"ErrorRegister_{d}", 16, 8, False, 1, 0, 0, 255, "", MASTER),
        sig(f"VendorCode_{d}", 24, 8, False, 1, 0, 0, 255, "", MASTER),
        sig(f"VendorData_{d}", 32, 32, False, 1, 0, 0, 4294967295, "", MASTER),
    ], None, f"Emergency of drive {d} (node {node}), event, inhibit time 100 ms"))
    msgs.append((0x700 + node, f"Heartbeat_{d}", 1, d, [
        sig(f"NmtState_{d}", 0, 8, False, 1, 0, 0, 127, "", MASTER),
    ], 100, f"Heartbeat of drive {d} (node {node}); boot-up message is state 0"))

msgs.append((0x700 + MASTER_NODE_ID, "Heartbeat_SPEED_CTRL", 1, MASTER, [
    sig("NmtState_SPEED_CTRL", 0, 8, False, 1, 0, 0, 127, "", ALL_DRIVES),
], 100, f"Heartbeat of the master (node {MASTER_NODE_ID}); drives time out after 250 ms"))

for (mid, name, dlc, prod, sigs, cyc, com) in msgs:
    if name.startswith("Heartbeat_"):
        signame = "NmtState_" + name[len("Heartbeat_"):]
        vals.append(f'VAL_ {mid} {signame} 0 "BootUp" 4 "Stopped" 5 "Operational" '
                    f'127 "PreOperational" ;')

out = []
out.append('VERSION "hil-rig drive network 1.0"')
out.append("")
out.append("NS_ :")
for ns in ["CM_", "BA_DEF_", "BA_", "VAL_", "BA_DEF_DEF_", "VAL_TABLE_", "SIG_VALTYPE_"]:
    out.append("\t" + ns)
out.append("")
out.append("BS_:")
out.append("")
out.append("BU_: " + " ".join([MASTER] + DRIVES + [CLOCK]))
out.append("")
for (mid, name, dlc, prod, sigs, cyc, com) in msgs:
    out.append(f"BO_ {mid} {name}: {dlc} {prod}")
    out.extend(sigs)
    out.append("")
out.append('CM_ "HIL rig drive network (CANopen-style, CiA 408-like valve drives), 1 Mbit/s, '
           'little-endian signals";')
out.append(f'CM_ BU_ {MASTER} "Layer-3 speed controller, CANopen master, node id {MASTER_NODE_ID}";')
for i, d in enumerate(DRIVES):
    out.append(f'CM_ BU_ {d} "Winch drive {d}, CANopen node id {i + 1} (played by the simulator)";')
out.append(f'CM_ BU_ {CLOCK} "The lockstep time master (hil-simulator): TIME after each step, lockstep only";')
for (mid, name, dlc, prod, sigs, cyc, com) in msgs:
    out.append(f'CM_ BO_ {mid} "{com}";')
out.append('BA_DEF_ BO_ "GenMsgCycleTime" INT 0 65535;')
out.append('BA_DEF_ BO_ "GenMsgSendType" ENUM "Cyclic","Event","Sync";')
out.append('BA_DEF_ "Baudrate" INT 0 1000000;')
out.append('BA_DEF_ "BusType" STRING ;')
out.append('BA_DEF_DEF_ "GenMsgCycleTime" 0;')
out.append('BA_DEF_DEF_ "GenMsgSendType" "Event";')
out.append('BA_DEF_DEF_ "Baudrate" 1000000;')
out.append('BA_DEF_DEF_ "BusType" "CAN";')
out.append('BA_ "Baudrate" 1000000;')
out.append('BA_ "BusType" "CAN";')
for (mid, name, dlc, prod, sigs, cyc, com) in msgs:
    if cyc is not None:
        out.append(f'BA_ "GenMsgCycleTime" BO_ {mid} {cyc};')
        kind = 0 if name.startswith("Heartbeat") or name == "SYNC" else 2
        out.append(f'BA_ "GenMsgSendType" BO_ {mid} {kind};')
out.extend(vals)
print("\n".join(out))
