#!/usr/bin/python3
"""An on-board computer for heli-hil, written from docs/protocol.md alone.

No vision: it holds the trim attitude on the AHRS and gyros, the heading it is given and the
height it is given on the radio altimeter (levelled by the AHRS and complemented by the
accelerometers), through the design point's control response. Every estimate it reports says
so: no position (status lost, integrity unusable).

The simulation starts it with --connect HOST:PORT (heli-hil run ... --onboard-program THIS):

    heli-hil run examples/python_onboard/hover.yaml --onboard-program examples/python_onboard/onboard.py

Standard library and numpy only. It speaks lockstep (each side waits for the other): it answers
every sensor frame, sends a vision cycle for every field, and sends a lost answer again.
"""
import argparse
import math
import re
import select
import socket
import struct
import sys
import zlib

import numpy as np

# ---- the wire (docs/protocol.md, "Every message") ----

MAGIC = b"HHIL"
VERSION = 6
HEADER = struct.Struct("<4sHHIII")  # magic, version, type, sequence, payload size, CRC-32
HELLO, HELLO_ACK, SENSOR_FRAME, FIELD, COMMAND, VISION_CYCLE, BYE = range(1, 8)
MAX_DATAGRAM_PAYLOAD = 8192
MAX_STREAM_PAYLOAD = 2048 * 2048 + 64
LOCKSTEP = 0
SOFTWARE = b"python_onboard example 1"
G = 9.80665  # standard gravity [m/s^2]


class Refused(Exception):
    """A message this side does not take (counted, never trusted)."""


def encode(msg_type, seq, payload):
    header = HEADER.pack(MAGIC, VERSION, msg_type, seq, len(payload), 0)
    crc = zlib.crc32(header + payload) & 0xFFFFFFFF
    return HEADER.pack(MAGIC, VERSION, msg_type, seq, len(payload), crc) + payload


def check_header(header_bytes, limit):
    """(type, seq, size) of a header that passes the magic, version, type and size checks."""
    magic, version, msg_type, seq, size, crc = HEADER.unpack(header_bytes)
    if magic != MAGIC or version != VERSION or not HELLO <= msg_type <= BYE or size > limit:
        raise Refused(f"header: magic {magic!r}, version {version}, type {msg_type}, size {size}")
    return msg_type, seq, size, crc


def check_crc(header_bytes, payload, crc):
    zeroed = header_bytes[:16] + b"\0\0\0\0"
    if zlib.crc32(zeroed + payload) & 0xFFFFFFFF != crc:
        raise Refused("CRC")


class Reader:
    """Little-endian fields off a payload; any shortfall or leftover refuses the message."""

    def __init__(self, data):
        self.data, self.at = data, 0

    def get(self, fmt):
        s = struct.Struct("<" + fmt)
        if self.at + s.size > len(self.data):
            raise Refused("payload too short")
        values = s.unpack_from(self.data, self.at)
        self.at += s.size
        return values if len(values) > 1 else values[0]

    def finite(self, n=1):
        values = self.get(f"{n}d")
        values = values if n > 1 else (values,)
        if not all(math.isfinite(v) for v in values):
            raise Refused("a number that must be finite is not")
        return values if n > 1 else values[0]

    def flag(self):
        v = self.get("B")
        if v > 1:
            raise Refused("a flag that is neither 0 nor 1")
        return bool(v)

    def count(self, limit, item_bytes):
        n = self.get("B")
        if n > limit or self.at + n * item_bytes > len(self.data):
            raise Refused("a count beyond its limit or its bytes")
        return n

    def end(self):
        if self.at != len(self.data):
            raise Refused("bytes left over")


# ---- messages ----

def parse_hello(payload):
    r = Reader(payload)
    mode, sim_udp_port, config_bytes = r.get("BHI")
    if config_bytes > 1 << 20:
        raise Refused("configuration too long")
    config = r.get(f"{config_bytes}s").decode("utf-8")
    count = r.get("H")
    design = np.array(r.finite(count) if count > 1 else [r.finite()])
    r.end()
    return mode, sim_udp_port, config, design


def parse_sensor_frame(payload):
    r = Reader(payload)
    frame = {"t_us": r.get("q"), "control": r.flag(), "has_field": r.flag()}
    frame["field_seq"], frame["field_t_us"] = r.get("Iq")
    north, east, height, heading, _, _ = r.finite(6)
    frame["reference"] = {"north_m": north, "east_m": east, "height_m": height, "psi": heading}
    frame["follow_target"], frame["fly"] = r.flag(), r.flag()
    frame["imu"] = []
    for _ in range(r.count(32, 57)):
        t_us = r.get("q")
        f_and_w = r.finite(6)
        frame["imu"].append((t_us, np.array(f_and_w[:3]), np.array(f_and_w[3:]), r.flag()))
    frame["ahrs"] = [(r.get("q"), r.finite(3), r.flag()) for _ in range(r.count(32, 33))]
    frame["altimeter"] = [(r.get("q"), r.finite(), r.flag()) for _ in range(r.count(32, 17))]
    for _ in range(r.count(32, 81)):  # the servos' own reports: this computer has no use for them
        r.get("q"), r.finite(4), r.get("q"), r.finite(4), r.flag()
    r.end()
    return frame


def parse_field(payload):
    r = Reader(payload)
    field_seq, cycle_us, exposure_start_us, exposure_end_us, parity, width, height = r.get("IqqqBHH")
    if (width > 0) != (height > 0) or width > 2048 or height > 2048 or parity > 1:
        raise Refused("field size or parity")
    r.get(f"{width * height}s")  # the pixels: no vision here
    r.end()
    return field_seq, cycle_us


def no_estimate(image_t_us, latency_us):
    """A NavEstimate that has no position (docs/protocol.md, 'An estimate with no position')."""
    identity8 = np.eye(8).flatten()
    nav = struct.pack("<qq", image_t_us, image_t_us + latency_us)
    nav += struct.pack("<8d", *([0.0] * 8))
    nav += struct.pack("<64d", *identity8)
    nav += struct.pack("<iiBBI", 0, 0, 2, 0, 0)         # used, tracked, lost, not aided, no faults
    nav += struct.pack("<dBI", math.inf, 2, 1 << 5)     # HPL infinite, unusable (lost)
    nav += struct.pack("<B6d", 0, *([0.0] * 6))         # no target
    nav += struct.pack("<16d", *np.eye(4).flatten())
    nav += struct.pack("<ddBI", 0.0, math.inf, 2, 1 << 5)
    assert len(nav) == 817
    return nav


# ---- the controller: attitude, heading and height hold through the design point ----

def wrap_pi(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


class HoverHold:
    """Desired angular and climb accelerations from attitude, heading and height errors, turned
    into sticks through the design point's inverse control response."""

    # Attitude loops [1/s] and rate loops [1/s]; heading; height [1/s] and climb rate [1/s].
    ROLL, ROLL_RATE = 3.0, 8.0
    PITCH, PITCH_RATE = 2.0, 6.0
    HEADING, YAW_RATE, MAX_YAW_RATE = 1.0, 4.0, 0.3
    HEIGHT, CLIMB_RATE, MAX_CLIMB_MPS = 0.8, 2.0, 1.5
    # The height filter: the accelerometers' vertical acceleration corrected by the levelled
    # radio height (second order, 2 rad/s, damping 0.7).
    FILTER_RAD_S, FILTER_DAMPING = 2.0, 0.7

    def __init__(self, design):
        self.trim_sticks = design[0:4]
        self.trim_theta, self.trim_phi = design[4], design[5]
        self.per_stick = design[6:22].reshape(4, 4)   # rows p' q' r' h''; columns the sticks
        self.per_rate = design[22:38].reshape(4, 4)   # columns p, q, r [rad/s], h' [m/s]
        self.attitude = None                          # roll, pitch, heading [rad]
        self.omega = np.zeros(3)                      # body rates [rad/s]
        self.height, self.climb = None, 0.0           # [m], [m/s] up
        self.last_imu_us = None

    def on_imu(self, t_us, f_body, omega_body):
        self.omega = omega_body
        if self.attitude is not None and self.height is not None and self.last_imu_us is not None:
            phi, theta, _ = self.attitude
            down_f = -math.sin(theta) * f_body[0] + math.sin(phi) * math.cos(theta) * f_body[1] \
                + math.cos(phi) * math.cos(theta) * f_body[2]
            dt = (t_us - self.last_imu_us) * 1e-6
            up_accel = -(down_f + G)
            self.height += self.climb * dt + 0.5 * up_accel * dt * dt
            self.climb += up_accel * dt
        self.last_imu_us = t_us

    def on_ahrs(self, phi, theta, psi):
        self.attitude = (phi, theta, psi)

    def on_altimeter(self, slant_range_m, dt_s):
        if self.attitude is None:
            return
        phi, theta, _ = self.attitude
        measured = slant_range_m * math.cos(phi) * math.cos(theta)
        if self.height is None:
            self.height = measured
            return
        error = measured - self.height
        self.height += 2 * self.FILTER_DAMPING * self.FILTER_RAD_S * dt_s * error
        self.climb += self.FILTER_RAD_S ** 2 * dt_s * error

    def sticks(self, reference):
        """Collective, lon cyclic, lat cyclic, pedal (-1..1), or the trim before the sensors speak."""
        if self.attitude is None or self.height is None:
            return self.trim_sticks.copy()
        phi, theta, psi = self.attitude
        p, q, r = self.omega
        yaw_rate = np.clip(self.HEADING * wrap_pi(reference["psi"] - psi), -self.MAX_YAW_RATE, self.MAX_YAW_RATE)
        climb = np.clip(self.HEIGHT * (reference["height_m"] - self.height), -self.MAX_CLIMB_MPS, self.MAX_CLIMB_MPS)
        wanted = np.array([
            self.ROLL_RATE * (self.ROLL * (self.trim_phi - phi) - p),
            self.PITCH_RATE * (self.PITCH * (self.trim_theta - theta) - q),
            self.YAW_RATE * (yaw_rate - r),
            self.CLIMB_RATE * (climb - self.climb),
        ])
        # The plant's own response to its rates is taken out; what is left the sticks must give.
        rates = np.array([p, q, r, self.climb])
        delta = np.linalg.solve(self.per_stick, wanted - self.per_rate @ rates)
        return np.clip(self.trim_sticks + delta, -1.0, 1.0)


# ---- the session ----

class Onboard:
    def __init__(self, host, port):
        self.stream = socket.create_connection((host, port), timeout=30)
        self.stream.settimeout(None)
        self.stream.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.udp = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.udp.bind((self.stream.getsockname()[0], 0))
        self.seq = {"stream": 1, "udp": 1}
        self.counters = dict.fromkeys(
            ["frames", "frames_lost", "frames_stale", "rejected", "fields", "fields_missed",
             "estimate_timeouts", "vision_cycles"], 0)
        self.fields = {}            # field_seq -> the tick of its vision cycle [us], arrived and not yet taken
        self.newest = {}            # the newest sample taken of each kind [us]
        self.last_frame_seq = 0
        self.answers = {}           # frame seq -> the datagram that answered it (sent again on a repeat)
        self.image_t_us = 0         # the newest field's image time
        self.sticks = None

    # The stream: one message at a time, whole.
    def recv_exact(self, n):
        data = b""
        while len(data) < n:
            chunk = self.stream.recv(n - len(data))
            if not chunk:
                raise EOFError("the simulation closed the stream")
            data += chunk
        return data

    def read_stream_message(self):
        header = self.recv_exact(HEADER.size)
        msg_type, seq, size, crc = check_header(header, MAX_STREAM_PAYLOAD)  # a bad header breaks the stream
        payload = self.recv_exact(size)
        try:
            check_crc(header, payload, crc)
        except Refused:
            self.counters["rejected"] += 1
            return None, None
        return msg_type, payload

    def send_stream(self, msg_type, payload):
        self.stream.sendall(encode(msg_type, self.seq["stream"], payload))
        self.seq["stream"] += 1

    def send_datagram(self, msg_type, payload):
        message = encode(msg_type, self.seq["udp"], payload)
        self.seq["udp"] += 1
        self.udp.sendto(message, self.sim_udp)
        return message

    def handshake(self):
        msg_type, payload = self.read_stream_message()
        if msg_type != HELLO:
            raise Refused(f"expected a hello, got type {msg_type}")
        mode, sim_udp_port, config, design = parse_hello(payload)
        if mode != LOCKSTEP:
            raise SystemExit("python_onboard: this example speaks lockstep only (heli-hil run --onboard lockstep)")
        if len(design) != 38:
            raise Refused(f"design point of {len(design)} numbers, 38 expected")
        latency = re.search(r"^vision_latency_ms:\s*([0-9.eE+-]+)", config, re.MULTILINE)
        self.latency_us = round(float(latency.group(1)) * 1000) if latency else 40000
        self.sim_udp = (self.stream.getpeername()[0], sim_udp_port)
        self.control = HoverHold(design)
        self.send_stream(HELLO_ACK, struct.pack("<HH", self.udp.getsockname()[1], len(SOFTWARE)) + SOFTWARE)

    def pump_stream(self):
        msg_type, payload = self.read_stream_message()
        if msg_type == FIELD:
            field_seq, cycle_us = parse_field(payload)
            self.fields[field_seq] = cycle_us
        elif msg_type == BYE:
            raise EOFError("bye")

    def wait_field(self, field_seq):
        # The field went before its frame, but on the stream: a datagram may overtake it.
        while field_seq not in self.fields:
            self.pump_stream()
        return self.fields.pop(field_seq)

    def take_datagram(self):
        data, sender = self.udp.recvfrom(65536)
        if sender != self.sim_udp or len(data) < HEADER.size:
            raise Refused("a datagram from elsewhere, or shorter than a header")
        msg_type, seq, size, crc = check_header(data[:HEADER.size], MAX_DATAGRAM_PAYLOAD)
        if size != len(data) - HEADER.size or msg_type != SENSOR_FRAME:
            raise Refused("size or type")
        check_crc(data[:HEADER.size], data[HEADER.size:], crc)
        if seq <= self.last_frame_seq:  # lockstep: its answer was lost; the same answer again
            if seq in self.answers:
                self.udp.sendto(self.answers[seq], self.sim_udp)
            return
        frame = parse_sensor_frame(data[HEADER.size:])
        self.counters["frames"] += 1
        self.counters["frames_lost"] += seq - self.last_frame_seq - 1
        self.last_frame_seq = seq
        self.take_samples(frame)
        if frame["has_field"]:  # in lockstep every field is answered by a vision cycle
            cycle_us = self.wait_field(frame["field_seq"])
            self.image_t_us = frame["field_t_us"]
            self.counters["fields"] += 1
            self.counters["vision_cycles"] += 1
            self.send_stream(VISION_CYCLE, struct.pack("<Iq", frame["field_seq"], cycle_us)
                             + no_estimate(self.image_t_us, self.latency_us) + struct.pack("<H", 0))
        self.answer(seq, frame)

    def take_samples(self, frame):
        # A frame repeats the newest samples of the one before: only newer ones are new.
        for kind in ("imu", "ahrs", "altimeter"):
            for sample in frame[kind]:
                t_us, valid = sample[0], sample[-1]
                if t_us <= self.newest.get(kind, -1):
                    continue
                dt_s = (t_us - self.newest[kind]) * 1e-6 if kind in self.newest else 0.04
                self.newest[kind] = t_us
                if not valid:
                    continue
                if kind == "imu":
                    self.control.on_imu(t_us, sample[1], sample[2])
                elif kind == "ahrs":
                    self.control.on_ahrs(*sample[1])
                else:
                    self.control.on_altimeter(sample[1], dt_s)

    def answer(self, seq, frame):
        reference = frame["reference"]
        payload = struct.pack("<IqB", seq, frame["t_us"], frame["control"])
        if frame["control"]:
            self.sticks = self.control.sticks(reference)
            self.counters["estimate_timeouts"] += 1  # every controller cycle is on the aiding sensors alone
        sticks = self.sticks if frame["control"] else np.zeros(4)
        payload += struct.pack("<q4d", frame["t_us"], *sticks)
        payload += no_estimate(self.image_t_us, self.latency_us)
        c = self.control
        payload += struct.pack("<BBB6dI", 1, 2 if frame["fly"] else 0, 0, reference["north_m"], reference["east_m"],
                               c.trim_phi, c.trim_theta, reference["psi"], reference["height_m"], 0)
        payload += struct.pack("<8I", *self.counters.values())
        self.answers[seq] = self.send_datagram(COMMAND, payload)
        self.answers.pop(seq - 8, None)

    def run(self):
        self.handshake()
        while True:
            readable, _, _ = select.select([self.stream, self.udp], [], [], 30.0)
            if not readable:
                raise TimeoutError("nothing from the simulation for 30 s")
            if self.stream in readable:
                self.pump_stream()  # a stream header that fails its checks ends the session
            if self.udp in readable:
                try:
                    self.take_datagram()
                except Refused:
                    self.counters["rejected"] += 1


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--connect", required=True, help="the simulation's HOST:PORT")
    host, port = parser.parse_args().connect.rsplit(":", 1)
    onboard = Onboard(host, int(port))
    try:
        onboard.run()
    except EOFError:
        pass  # the run is over
    print(f"python_onboard: {onboard.counters}", file=sys.stderr)


if __name__ == "__main__":
    main()
