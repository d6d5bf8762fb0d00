#!/usr/bin/env python3
"""Writes the binary seeds of the fuzz targets (tests/fuzz/corpus/<target>/*.bin): CAN frames as the
virtual bus carries them (struct can_frame / canfd_frame), CANopen conversations in the framing the
targets read (fuzz_input.h: little-endian fields), and masked WebSocket frames of a Foxglove client.
The text seeds are written by hand. Rerun after changing a target's input layout:
    python3 tests/fuzz/make_binary_seeds.py
"""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
CAN_EFF_FLAG, CAN_RTR_FLAG, CAN_ERR_FLAG = 0x80000000, 0x40000000, 0x20000000
CANFD_BRS, CANFD_FDF = 0x01, 0x04


def can_frame(can_id, data=b"", dlc=None, len8_dlc=0):
    """struct can_frame: id, len, pad, res, len8_dlc, data[8] (16 bytes)."""
    length = len(data) if dlc is None else dlc
    return struct.pack("<IBBBB8s", can_id, length, 0, 0, len8_dlc, data.ljust(8, b"\0"))


def canfd_frame(can_id, data, flags=CANFD_FDF):
    """struct canfd_frame: id, len, flags, res0, res1, data[64] (72 bytes)."""
    return struct.pack("<IBBBB64s", can_id, len(data), flags, 0, 0, data.ljust(64, b"\0"))


def write(target, name, data):
    folder = os.path.join(HERE, "corpus", target)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as out:
        out.write(data)


def sdo(node, command, index, sub, data=b"", response=False):
    cob = (0x580 if response else 0x600) + node
    return can_frame(cob, bytes([command]) + struct.pack("<HB", index, sub) + data.ljust(4, b"\0"))


def timed(frames, step_us=1000):
    """Each frame after a u16 time step, as the CANopen targets read them."""
    return b"".join(struct.pack("<H", step_us) + f for f in frames)


# can_packet: one packet each of every kind.
write("can_packet", "classic_sdo.bin", can_frame(0x601, bytes([0x40, 0x41, 0x60, 0, 0, 0, 0, 0])))
write("can_packet", "extended.bin", can_frame(0x12345678 | CAN_EFF_FLAG, b"\x01\x02"))
write("can_packet", "remote.bin", can_frame(0x701 | CAN_RTR_FLAG, dlc=1))
write("can_packet", "len8_dlc.bin", can_frame(0x123, bytes(range(8)), len8_dlc=0xE))
write("can_packet", "error_busoff.bin", can_frame(CAN_ERR_FLAG | 0x40, bytes(8)))
write("can_packet", "fd_brs.bin", canfd_frame(0x181, bytes(range(12)), CANFD_FDF | CANFD_BRS))
write("can_packet", "fd_64.bin", canfd_frame(0x18000001 | CAN_EFF_FLAG, bytes(range(64))))

# canopen_decoders: node, SYNC COB-ID (u16), a PDO mapping (count, then index u16, sub u8, type u8 each),
# the heartbeat consumer time (ms), then timed frames.
header = bytes([1]) + struct.pack("<H", 0x080) + bytes([3]) + \
    struct.pack("<HBB", 0x6041, 0, 2) + struct.pack("<HBB", 0x6064, 0, 5) + struct.pack("<HBB", 0x6077, 0, 3) + \
    bytes([100])
frames = [
    can_frame(0x000, bytes([0x01, 0x00])),                        # NMT start all
    can_frame(0x000, bytes([0x81, 0x01])),                        # NMT reset node 1
    can_frame(0x701, bytes([0x00])),                              # boot-up
    can_frame(0x701, bytes([0x05])),                              # heartbeat operational
    can_frame(0x701 | CAN_RTR_FLAG, dlc=1),                       # node guarding request
    can_frame(0x701, bytes([0x85])),                              # guard response, toggle
    can_frame(0x080),                                             # SYNC
    can_frame(0x080, bytes([17])),                                # SYNC with counter
    can_frame(0x081, bytes([0x10, 0x81, 0x11, 0, 0, 0, 0, 0])),   # EMCY 8110h
    can_frame(0x081, bytes(8)),                                   # EMCY error reset
    can_frame(0x181, struct.pack("<Hih", 0x0637, 123456, -42)),   # TPDO1: statusword, position, torque
    sdo(1, 0x40, 0x6041, 0),                                      # SDO upload request
    sdo(1, 0x4B, 0x6041, 0, b"\x37\x06", response=True),          # expedited upload response
    sdo(1, 0x80, 0x6041, 0, struct.pack("<I", 0x06020000), response=True),  # abort
]
write("canopen_decoders", "conversation.bin", header + timed(frames))

# sdo_server: node, max download size - 1, then (time step, request frame) pairs.
server_requests = [
    sdo(1, 0x40, 0x1000, 0),                                   # expedited upload u32
    sdo(1, 0x2B, 0x1017, 0, struct.pack("<H", 100)),           # expedited download u16
    sdo(1, 0x2F, 0x6060, 0, b"\x08"),                          # expedited download i8, in range
    sdo(1, 0x2F, 0x6060, 0, b"\x7f"),                          # out of range
    sdo(1, 0x40, 0x1008, 0),                                   # segmented upload of the name
    can_frame(0x601, bytes([0x60]) + bytes(7)),                # upload segment, toggle 0
    can_frame(0x601, bytes([0x70]) + bytes(7)),                # toggle 1
    can_frame(0x601, bytes([0x60]) + bytes(7)),
    can_frame(0x601, bytes([0x70]) + bytes(7)),
    sdo(1, 0x21, 0x1008, 0, struct.pack("<I", 9)),             # segmented download to a constant
    sdo(1, 0x21, 0x607A, 0, struct.pack("<I", 4)),             # segmented download, 4 bytes
    can_frame(0x601, bytes([0x07, 1, 2, 3, 4, 0, 0, 0])),      # last segment, 3 bytes unused
    sdo(1, 0x80, 0x607A, 0, struct.pack("<I", 0x05040000)),    # client abort
]
write("sdo_server", "transfers.bin", bytes([0, 63]) + timed(server_requests))

# sdo_client: node, max upload size - 1, then the first transfer (index u16, sub u8, choice u8: odd =
# upload, even = download of 1 + choice / 2 bytes, the bytes follow), then (time step, response frame) pairs.
client_upload = bytes([0, 63]) + struct.pack("<HBB", 0x1008, 0, 1) + timed([
    sdo(1, 0x41, 0x1008, 0, struct.pack("<I", 10), response=True),          # segmented, 10 bytes
    can_frame(0x581, bytes([0x00]) + b"legben"),                            # segment, toggle 0
    can_frame(0x581, bytes([0x10 | 0x05 | 0x01]) + b"ch\0"),                # last, toggle 1, 2 bytes
]) + struct.pack("<HBB", 0x6041, 0, 1) + timed([
    sdo(1, 0x4B, 0x6041, 0, b"\x37\x06", response=True),                    # expedited upload
])
write("sdo_client", "uploads.bin", client_upload)
client_download = bytes([0, 63]) + struct.pack("<HBB", 0x607A, 0, 2) + bytes([1, 2]) + timed([
    sdo(1, 0x60, 0x607A, 0, response=True),                                 # download response
]) + struct.pack("<HBB", 0x1008, 0, 20) + bytes(range(11)) + timed([
    sdo(1, 0x60, 0x1008, 0, response=True),                                 # segmented: initiate ok
    can_frame(0x581, bytes([0x20]) + bytes(7)),                             # segment response toggle 0
    can_frame(0x581, bytes([0x30]) + bytes(7)),                             # toggle 1
], step_us=40000)
write("sdo_client", "downloads.bin", client_download)


def ws_frame(payload, opcode=0x1, fin=True, mask=b"\x37\xfa\x21\x3d"):
    """A client's (masked) WebSocket frame, RFC 6455 5.2."""
    head = bytes([(0x80 if fin else 0) | opcode])
    n = len(payload)
    if n < 126:
        head += bytes([0x80 | n])
    elif n < 65536:
        head += bytes([0x80 | 126]) + struct.pack(">H", n)
    else:
        head += bytes([0x80 | 127]) + struct.pack(">Q", n)
    masked = bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
    return head + mask + masked


subscribe = b'{"op":"subscribe","subscriptions":[{"id":1,"channelId":1},{"id":2,"channelId":3}]}'
unsubscribe = b'{"op":"unsubscribe","subscriptionIds":[1]}'
write("dashboard_websocket", "subscribe.bin", ws_frame(subscribe) + ws_frame(unsubscribe))
write("dashboard_websocket", "fragmented.bin",
      ws_frame(subscribe[:20], fin=False) + ws_frame(b"", opcode=0x9) + ws_frame(subscribe[20:], opcode=0x0))
write("dashboard_websocket", "advertise_and_close.bin",
      ws_frame(b'{"op":"advertise","channels":[]}') + ws_frame(b"\x01\x00\x00\x00", opcode=0x2) +
      ws_frame(struct.pack(">H", 1000) + b"bye", opcode=0x8))
