"""A CiberRato client with the stock Python client's exact expectations (protocol.md §5.1).

Written for ciberpath's tests from the specification of pClient's croblink.py: it registers like
CRobLinkAngs, reads the Reply with at most 1024 bytes and strips the last byte (the NUL), parses
with xml.sax and requires the attributes croblink requires (Reply Status, Parameters NBeacons and
SimTime, Measures Time, Leds with all three LEDs, Buttons with both, BeaconSensor ids in order),
reads Measures with at most 4096 bytes, and drives like driveMotors / finish do.

Usage: python3 pclient_like.py HOST PORT CYCLES
Prints one JSON object; exits non-zero on any protocol violation.
"""
import json
import socket
import sys
from xml import sax


class Handler(sax.ContentHandler):
    def __init__(self):
        super().__init__()
        self.status = 0
        self.m = {"ir": [None] * 4, "beacons": []}

    def startElement(self, name, attrs):
        if name == "Reply":
            self.status = 0 if attrs.get("Status") == "Ok" else -1
        elif name == "Parameters":
            self.m["nBeacons"] = attrs["NBeacons"]
            self.m["simTime"] = attrs["SimTime"]
        elif name == "Measures":
            self.m["time"] = int(attrs["Time"])
        elif name == "Sensors":
            if "Compass" in attrs.keys():
                self.m["compass"] = float(attrs["Compass"])
            if "Collision" in attrs.keys():
                self.m["collision"] = attrs["Collision"] == "Yes"
            if "Ground" in attrs.keys():
                self.m["ground"] = int(attrs["Ground"])
        elif name == "IRSensor":
            i = int(attrs["Id"])
            if i >= 4:
                raise ValueError("IRSensor id out of range")
            self.m["ir"][i] = float(attrs["Value"])
        elif name == "BeaconSensor":
            i = int(attrs["Id"])
            if i != len(self.m["beacons"]):
                raise ValueError("BeaconSensor ids out of order")
            v = attrs["Value"]
            self.m["beacons"].append(None if v == "NotVisible" else float(v))
        elif name == "GPS":
            self.m["x"] = float(attrs["X"])
            self.m["y"] = float(attrs["Y"])
        elif name == "Leds":
            self.m["endLed"] = attrs["EndLed"] == "On"
            self.m["returningLed"] = attrs["ReturningLed"] == "On"
            self.m["visitingLed"] = attrs["VisitingLed"] == "On"
        elif name == "Buttons":
            self.m["start"] = attrs["Start"] == "On"
            self.m["stop"] = attrs["Stop"] == "On"


def parse(data):
    if not data or data[-1:] != b"\0":
        raise ValueError("datagram does not end with NUL: %r" % data[-10:])
    handler = Handler()
    sax.parseString(data[:-1], handler)
    return handler


def main():
    host, port, cycles = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.settimeout(2.0)
    msg = '<Robot Id="1" Name="pClient1">'
    for i, a in enumerate([0.0, 60.0, -60.0, 180.0]):
        msg += '<IRSensor Id="' + str(i) + '" Angle="' + str(a) + '" />'
    msg += "</Robot>"
    sock.sendto(msg.encode(), (host, port))
    data, (_, robot_port) = sock.recvfrom(1024)
    reply = parse(data)
    if reply.status != 0:
        raise SystemExit("registration refused")
    out = {"nBeacons": reply.m["nBeacons"], "simTime": reply.m["simTime"],
           "reply_port_differs": robot_port != port, "times": []}

    def read():
        d, _ = sock.recvfrom(4096)
        return parse(d).m

    m = read()
    while not m.get("start"):
        m = read()
    driven = 0
    while driven < cycles:
        m = read()
        out["times"].append(m["time"])
        sock.sendto(b'<Actions LeftMotor="0.1" RightMotor="0.1"/>', (host, robot_port))
        driven += 1
    sock.sendto(b'<Actions LeftMotor="0.0" RightMotor="0.0" EndLed="On"/>', (host, robot_port))
    for _ in range(20):
        m = read()
        if m.get("endLed"):
            break
    out["endLed"] = m.get("endLed", False)
    out["last_ir"] = m["ir"]
    print(json.dumps(out))


if __name__ == "__main__":
    main()
