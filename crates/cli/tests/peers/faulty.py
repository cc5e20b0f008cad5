"""Faulty CiberRato agents for ciberpath's tests, one per MODE, written from protocol.md with the
standard library only (port 6000 hard-coded, like the stock clients):

* ``crash``: registers, answers cycles 0-9 (wheels still), then exits with status 3;
* ``hang``: registers, then never answers; it ignores SIGTERM and starts a child that sleeps, so
  only KILL of its whole process group ends them;
* ``never``: never registers, sleeps;
* ``garbage``: registers, then answers every Measures with bytes that are not XML;
* ``skip``: registers, then answers only every other Measures (wheels still).

Usage: python3 faulty.py HOST MODE [MARKER]  (MARKER is put on the sleeping child's command line)
"""
import signal
import socket
import subprocess
import sys
import time

PORT = 6000
STILL = b'<Actions LeftMotor="0" RightMotor="0"/>'


def register(sock, host):
    sock.sendto(b'<Robot Id="1" Name="faulty"></Robot>', (host, PORT))
    _, robot = sock.recvfrom(1024)
    return robot


def main():
    host, mode = sys.argv[1], sys.argv[2]
    marker = sys.argv[3] if len(sys.argv) > 3 else "faulty"
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.settimeout(5.0)
    if mode == "never":
        time.sleep(1000)
        return
    robot = register(sock, host)
    if mode == "hang":
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        subprocess.Popen([sys.executable, "-c", "import time; time.sleep(1000)", marker])
        time.sleep(1000)
        return
    n = 0
    while True:
        try:
            sock.recvfrom(4096)
        except socket.timeout:
            return
        if mode == "crash" and n == 10:
            sys.exit(3)
        if mode == "garbage":
            sock.sendto(b"\x00\xffnot <xml at all", robot)
        elif mode != "skip" or n % 2 == 0:
            sock.sendto(STILL, robot)
        n += 1


if __name__ == "__main__":
    main()
