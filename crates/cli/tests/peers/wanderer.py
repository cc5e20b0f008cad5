"""A wandering CiberRato agent written for ciberpath's tests from protocol.md, standard library only.

Like the stock clients it has the port 6000 hard-coded and takes only a host: it registers as
robot 1 with its four IR sensors at 0, 60, -60 and 180 degrees, then answers every Measures with
one Actions: full speed ahead while the front sensor reads a far wall, a turn on the spot
otherwise (away from the nearer side). It never lights a LED, so its runs end at SimTime. It
prints the host first (the tests read it from agent.log) and exits when the simulator falls
silent for two seconds.

Usage: python3 wanderer.py HOST
"""
import re
import socket
import sys

PORT = 6000
IR = re.compile(rb'<IRSensor Id="(\d)" Value="([-0-9.]+)"')


def main():
    host = sys.argv[1]
    print("wanderer on " + host, flush=True)
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.settimeout(2.0)
    sensors = "".join(
        '<IRSensor Id="%d" Angle="%s" />' % (i, a) for i, a in enumerate([0.0, 60.0, -60.0, 180.0])
    )
    sock.sendto(('<Robot Id="1" Name="wanderer">' + sensors + "</Robot>").encode(), (host, PORT))
    try:
        data, robot = sock.recvfrom(1024)
    except socket.timeout:
        sys.exit("no reply from the simulator")
    if b'Status="Ok"' not in data:
        sys.exit("registration refused: %r" % data)
    cycles = 0
    while True:
        try:
            data, _ = sock.recvfrom(4096)
        except socket.timeout:
            break
        ir = {int(i): float(v) for i, v in IR.findall(data)}
        front, left, right = ir.get(0, 0.0), ir.get(1, 0.0), ir.get(2, 0.0)
        if front > 2.0 or left > 3.5 or right > 3.5:
            speeds = (-0.1, 0.1) if right > left else (0.1, -0.1)
        else:
            speeds = (0.15, 0.15)
        sock.sendto(
            ('<Actions LeftMotor="%g" RightMotor="%g"/>' % speeds).encode(), robot
        )
        cycles += 1
    print("wanderer: %d Measures answered" % cycles)


if __name__ == "__main__":
    main()
